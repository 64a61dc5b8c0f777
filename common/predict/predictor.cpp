#include "common/predict/predictor.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "common/models/model_io.hpp"

namespace surveyor::predict {

Predictor::Predictor(std::unique_ptr<models::MapPredictor> model, const Thresholds& thresholds)
    : model_(std::move(model)), thresholds_(thresholds) {
  if (!model_) throw std::invalid_argument("Predictor: no model");
  validate(thresholds_, "Predictor");
}

Predictor Predictor::load(const std::filesystem::path& path, int threads) {
  auto loaded = models::load_map_predictor(path, threads);
  if (!has_thresholds(loaded.metadata)) {
    throw std::runtime_error(
        fmt::format("checkpoint {}: no predictor.delta_free / predictor.delta_obstacle in the metadata "
                    "(not tuned: run surveyor tune-predictor, or pass --delta-free and --delta-obstacle)",
                    path.string()));
  }
  const Thresholds t = read_thresholds(loaded.metadata, fmt::format("checkpoint {}", path.string()));
  return Predictor(std::move(loaded.model), t);
}

void Predictor::predict_batch(std::span<const std::uint8_t> cells, int batch, int width, int height,
                              std::vector<float>& probabilities) {
  model_->predict(cells, batch, height, width, probabilities);
}

std::vector<float> Predictor::predict(std::span<const std::uint8_t> cells, int width, int height) {
  std::vector<float> p;
  predict_batch(cells, 1, width, height, p);
  return p;
}

std::vector<float> Predictor::predict(const sim::KnowledgeMap& k) {
  return predict({k.values(), static_cast<std::size_t>(k.width() * k.height())}, k.width(), k.height());
}

std::vector<std::uint8_t> Predictor::synthesize(std::span<const std::uint8_t> cells, int width, int height) {
  return predict::synthesize(cells, predict(cells, width, height), thresholds_);
}

std::vector<std::uint8_t> Predictor::synthesize(const sim::KnowledgeMap& k) {
  return synthesize({k.values(), static_cast<std::size_t>(k.width() * k.height())}, k.width(), k.height());
}

void Predictor::set_thresholds(const Thresholds& thresholds) {
  validate(thresholds, "Predictor::set_thresholds");
  thresholds_ = thresholds;
}

}  // namespace surveyor::predict
