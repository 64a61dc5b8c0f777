#include "common/models/map_predictor.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "common/nn/init/init.hpp"
#include "common/nn/layers/activations.hpp"
#include "common/nn/layers/conv2d.hpp"
#include "common/nn/layers/conv_transpose2d.hpp"
#include "common/nn/layers/merge.hpp"

namespace surveyor::models {
namespace {

void validate(const MapPredictorConfig& c) {
  if (c.channels.empty() || c.channels.size() != c.strides.size() || c.channels.size() > 64) {
    throw std::invalid_argument(
        fmt::format("map predictor config: {} channel entries and {} strides (need 1..64 of each)", c.channels.size(),
                    c.strides.size()));
  }
  for (std::size_t i = 0; i < c.channels.size(); ++i) {
    if (c.channels[i] < 1 || c.channels[i] > 4096) {
      throw std::invalid_argument(fmt::format("map predictor config: channels[{}] = {}", i, c.channels[i]));
    }
    if (c.strides[i] != 1 && c.strides[i] != 2) {
      throw std::invalid_argument(fmt::format("map predictor config: strides[{}] = {} (1 or 2)", i, c.strides[i]));
    }
  }
  if (c.height < 1 || c.width < 1 || c.height % c.total_stride() != 0 || c.width % c.total_stride() != 0) {
    throw std::invalid_argument(fmt::format("map predictor config: {}x{} is not a multiple of the total stride {}",
                                            c.height, c.width, c.total_stride()));
  }
}

std::vector<int> int_list(const nlohmann::json& j, const char* name) {
  if (!j.contains(name) || !j.at(name).is_array()) {
    throw std::invalid_argument(fmt::format("map predictor config: '{}' missing or not a list", name));
  }
  std::vector<int> out;
  for (const auto& v : j.at(name)) {
    if (!v.is_number_integer())
      throw std::invalid_argument(fmt::format("map predictor config: '{}' holds a non-integer", name));
    out.push_back(v.get<int>());
  }
  return out;
}

}  // namespace

int MapPredictorConfig::total_stride() const {
  int s = 1;
  for (int v : strides) s *= v;
  return s;
}

nlohmann::json MapPredictorConfig::to_json() const {
  return {{"channels", channels}, {"strides", strides}, {"height", height}, {"width", width}};
}

MapPredictorConfig MapPredictorConfig::from_json(const nlohmann::json& j) {
  MapPredictorConfig c;
  c.channels = int_list(j, "channels");
  c.strides = int_list(j, "strides");
  if (!j.contains("height") || !j.at("height").is_number_integer() || !j.contains("width") ||
      !j.at("width").is_number_integer()) {
    throw std::invalid_argument("map predictor config: 'height' / 'width' missing or not integers");
  }
  c.height = j.at("height").get<int>();
  c.width = j.at("width").get<int>();
  validate(c);
  return c;
}

MapPredictor::MapPredictor(const MapPredictorConfig& config, int threads) : config_(config) {
  validate(config);
  using nn::Activation;
  graph_ = std::make_unique<nn::Graph>(nn::Shape{config.height, config.width, kPredictorInputChannels}, threads);
  nn::Graph& g = *graph_;
  const int depth = config.depth();
  int previous = nn::Graph::kInput;
  int in_channels = kPredictorInputChannels;
  for (int i = 0; i < depth; ++i) {
    const auto u = static_cast<std::size_t>(i);
    previous = g.add(fmt::format("enc{}", i + 1),
                     nn::Conv2d({.in_channels = in_channels,
                                 .out_channels = config.channels[u],
                                 .kernel = 3,
                                 .stride = config.strides[u],
                                 .padding = 1,
                                 .activation = Activation::kRelu}),
                     {previous});
    encoders_.push_back(previous);
    in_channels = config.channels[u];
  }
  decoders_.assign(static_cast<std::size_t>(depth), 0);
  for (int i = depth - 1; i >= 0; --i) {  // d_{i+1} undoes e_{i+1}
    const auto u = static_cast<std::size_t>(i);
    const bool last = i == 0;
    const int out_channels = last ? 1 : config.channels[u - 1];
    const int stride = config.strides[u];
    decoders_[u] = g.add(fmt::format("dec{}", i + 1),
                         nn::ConvTranspose2d({.in_channels = config.channels[u],
                                              .out_channels = out_channels,
                                              .kernel = 3,
                                              .stride = stride,
                                              .padding = 1,
                                              .output_padding = stride - 1,
                                              .activation = last ? Activation::kNone : Activation::kRelu}),
                         {previous});
    previous = last ? decoders_[u] : g.add(fmt::format("skip{}", i), nn::Add{}, {decoders_[u], encoders_[u - 1]});
  }
  g.finalize();
}

void MapPredictor::initialize(std::uint64_t seed) {
  nn::Rng rng(seed);
  for (int id : encoders_) nn::kaiming_normal_init(graph_->layer_as<nn::Conv2d>(id), rng);
  for (std::size_t i = decoders_.size(); i-- > 0;) {
    nn::kaiming_normal_init(graph_->layer_as<nn::ConvTranspose2d>(decoders_[i]), rng,
                            i == 0 ? 1.0 : 1.4142135623730951);
  }
}

int MapPredictor::padded(int n) const {
  const int s = config_.total_stride();
  return (n + s - 1) / s * s;
}

void MapPredictor::encode(std::span<const std::uint8_t> cells, int batch, int height, int width,
                          nn::Tensor& input) const {
  if (batch < 1 || height < 1 || width < 1 ||
      cells.size() !=
          static_cast<std::size_t>(batch) * static_cast<std::size_t>(height) * static_cast<std::size_t>(width)) {
    throw std::invalid_argument(
        fmt::format("MapPredictor::encode: {} cells for {} maps of {}x{}", cells.size(), batch, height, width));
  }
  const int ph = padded(height);
  const int pw = padded(width);
  input.resize(batch, {ph, pw, kPredictorInputChannels});
  input.set_zero();
  std::size_t i = 0;
  for (int n = 0; n < batch; ++n) {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x, ++i) {
        int channel = 0;
        switch (cells[i]) {
          case kCellFree:
          case kCellAgent: channel = 0; break;
          case kCellObstacle: channel = 1; break;
          case kCellUnknown: channel = 2; break;
          default:
            throw std::invalid_argument(
                fmt::format("MapPredictor::encode: cell value {} at map {} ({}, {})", cells[i], n, x, y));
        }
        input.at(n, y, x, channel) = 1.0f;
      }
    }
  }
}

void MapPredictor::valid_mask(int batch, int height, int width, std::vector<std::uint8_t>& mask) const {
  const int ph = padded(height);
  const int pw = padded(width);
  using nn::to_size;
  mask.assign(to_size(batch) * to_size(ph) * to_size(pw), 0);
  for (int n = 0; n < batch; ++n) {
    for (int y = 0; y < height; ++y) {
      std::fill_n(mask.begin() + static_cast<std::ptrdiff_t>((to_size(n) * to_size(ph) + to_size(y)) * to_size(pw)),
                  width, 1);
    }
  }
}

const nn::Tensor& MapPredictor::forward(const nn::Tensor& input) { return graph_->forward(input); }

void MapPredictor::backward(nn::Tensor& grad_logits) { graph_->backward(grad_logits); }

void MapPredictor::predict(std::span<const std::uint8_t> cells, int batch, int height, int width,
                           std::vector<float>& probabilities) {
  encode(cells, batch, height, width, input_);
  const nn::Tensor& logits = forward(input_);
  probabilities.resize(static_cast<std::size_t>(batch) * static_cast<std::size_t>(height) *
                       static_cast<std::size_t>(width));
  std::size_t i = 0;
  for (int n = 0; n < batch; ++n)
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) probabilities[i++] = nn::sigmoid(logits.at(n, y, x, 0));
}

nlohmann::json MapPredictor::architecture() const {
  return {{"config", config_.to_json()}, {"graph", graph_->architecture()}};
}

}  // namespace surveyor::models
