#pragma once
// The map predictor as the planners, the service and the tools use it: the trained network
// (f_prediction, common/models/map_predictor.hpp) plus its tuned thresholds (f_threshold, threshold.hpp).
//
//   auto predictor = predict::Predictor::load("deploy/models/predictor_d1.safetensors");
//   std::vector<float> p = predictor.predict(env.knowledge());      // P(obstacle) per cell
//   std::vector<std::uint8_t> map = predictor.synthesize(env.knowledge());  // thresholded + observed overlaid
//
// One Predictor is not thread-safe (the network keeps its activations); give each thread its own.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

#include "common/models/map_predictor.hpp"
#include "common/predict/threshold.hpp"
#include "common/sim/knowledge.hpp"

namespace surveyor::predict {

class Predictor {
 public:
  Predictor(std::unique_ptr<models::MapPredictor> model, const Thresholds& thresholds);

  // Loads a map_predictor checkpoint on `threads` threads with the δs in its metadata. Throws
  // std::runtime_error naming the file when it is missing, damaged, another model kind, or has no
  // (or invalid) thresholds.
  [[nodiscard]] static Predictor load(const std::filesystem::path& path, int threads = 1);

  // P(obstacle) per cell, [height * width], of a map of observation codes (free 0, unknown 15,
  // obstacle 30, agent 255). Throws std::invalid_argument on a size mismatch or another code.
  [[nodiscard]] std::vector<float> predict(std::span<const std::uint8_t> cells, int width, int height);
  [[nodiscard]] std::vector<float> predict(const sim::KnowledgeMap& knowledge);
  // `batch` maps of the same size in one forward pass: probabilities [batch][height * width].
  void predict_batch(std::span<const std::uint8_t> cells, int batch, int width, int height,
                     std::vector<float>& probabilities);

  // The paper's synthesised map: f_threshold(prediction) with the observed cells overlaid.
  [[nodiscard]] std::vector<std::uint8_t> synthesize(std::span<const std::uint8_t> cells, int width, int height);
  [[nodiscard]] std::vector<std::uint8_t> synthesize(const sim::KnowledgeMap& knowledge);

  [[nodiscard]] const Thresholds& thresholds() const { return thresholds_; }
  void set_thresholds(const Thresholds& thresholds);
  [[nodiscard]] models::MapPredictor& model() { return *model_; }

 private:
  std::unique_ptr<models::MapPredictor> model_;
  Thresholds thresholds_;
};

}  // namespace surveyor::predict
