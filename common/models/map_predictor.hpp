#pragma once
// The paper's map predictor: a symmetric convolutional autoencoder with a skip connection from each
// encoder layer to its decoder counterpart, mapping a partial observation to P(obstacle) per cell.
//
//   input   [H][W][3] one-hot of the observed state per cell (see encode_observation)
//   encoder e_1..e_L  Conv2d 3x3, stride s_i (1 or 2), padding 1, ReLU, channels c_i
//   decoder d_L..d_1  ConvTranspose2d 3x3, the same stride (output_padding s_i - 1, so each exactly
//                     undoes e_i's size change), ReLU, channels c_{i-1}; d_1 has 1 channel, no ReLU
//   skips   the input of d_{i-1} is d_i's output + e_{i-1}'s output (ResNet style, i = L..2)
//   output  [H][W][1] logits; sigmoid gives P(obstacle)
//
// The paper uses 11 + 11 layers; the default keeps that depth with widths that train at a useful rate on
// 2 cores (docs/NN.md, docs/BENCHMARKS.md). H and W must be multiples of total_stride(); maps are padded at
// the bottom and right to the next multiple, the padding encoded as all-zero cells and masked out of the
// loss (valid_mask).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/nn/graph.hpp"

namespace surveyor::models {

// Cell values of a partial observation (the paper's codes, as common/sim uses them).
inline constexpr std::uint8_t kCellFree = 0;
inline constexpr std::uint8_t kCellUnknown = 15;
inline constexpr std::uint8_t kCellObstacle = 30;
inline constexpr std::uint8_t kCellAgent = 255;  // the agent's cell, free

struct MapPredictorConfig {
  std::vector<int> channels{16, 32, 32, 64, 64, 64, 64, 96, 96, 96, 96};  // c_1..c_L of the encoder
  std::vector<int> strides{1, 2, 1, 2, 1, 2, 1, 2, 1, 2, 1};              // s_1..s_L (1 or 2)
  int height = 64;  // nominal (padded) input size the graph is checked against; any multiple of
  int width = 64;   // total_stride() works at run time

  [[nodiscard]] int depth() const { return static_cast<int>(channels.size()); }
  [[nodiscard]] int total_stride() const;
  [[nodiscard]] nlohmann::json to_json() const;
  // Throws std::invalid_argument naming the field that is missing or out of range.
  [[nodiscard]] static MapPredictorConfig from_json(const nlohmann::json& j);
};

// The network's input channels: 0 = observed free (or the agent), 1 = observed obstacle, 2 = unknown.
// Padding cells are 0 in all three.
inline constexpr int kPredictorInputChannels = 3;

class MapPredictor {
 public:
  explicit MapPredictor(const MapPredictorConfig& config, int threads = 1);

  // Kaiming-normal (He) weights for the ReLU layers, gain 1 for the output layer, zero biases.
  void initialize(std::uint64_t seed);

  // `n` rounded up to a multiple of total_stride().
  [[nodiscard]] int padded(int n) const;
  // One-hot encodes `batch` maps of height x width cell codes into input [batch][padded(h)][padded(w)][3].
  // Throws std::invalid_argument on a code other than the four above.
  void encode(std::span<const std::uint8_t> cells, int batch, int height, int width, nn::Tensor& input) const;
  // 1 for cells inside the height x width map, 0 for padding: [batch][padded(h)][padded(w)].
  void valid_mask(int batch, int height, int width, std::vector<std::uint8_t>& mask) const;

  // Logits [batch][H][W][1] for an encoded input [batch][H][W][3].
  const nn::Tensor& forward(const nn::Tensor& input);
  // Back-propagates dL/d(logits) (overwritten) through the latest forward.
  void backward(nn::Tensor& grad_logits);
  // P(obstacle) for `batch` maps of cell codes: probabilities [batch][height][width], padding cropped.
  void predict(std::span<const std::uint8_t> cells, int batch, int height, int width,
               std::vector<float>& probabilities);

  [[nodiscard]] const MapPredictorConfig& config() const { return config_; }
  [[nodiscard]] nn::Graph& graph() { return *graph_; }
  [[nodiscard]] nn::ParameterStore& parameters() { return graph_->parameters(); }
  [[nodiscard]] const nn::ParameterStore& parameters() const { return graph_->parameters(); }
  void set_threads(int threads) { graph_->set_threads(threads); }
  [[nodiscard]] nlohmann::json architecture() const;

 private:
  MapPredictorConfig config_;
  std::unique_ptr<nn::Graph> graph_;
  std::vector<int> encoders_;  // node ids e_1..e_L
  std::vector<int> decoders_;  // node ids d_1..d_L
  nn::Tensor input_;           // predict()'s encoded batch
};

}  // namespace surveyor::models
