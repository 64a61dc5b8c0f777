#pragma once
// Small predictor checkpoints and maps for the predictor service tests: a 2+2-layer net (a forward pass of
// a 16 x 16 map takes microseconds), so the tests time the service, not the network.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/models/map_predictor.hpp"
#include "common/models/model_io.hpp"
#include "common/predict/threshold.hpp"
#include "common/wire/messages.hpp"

namespace surveyor::testing {

// A tuned-looking checkpoint of a tiny predictor with weights drawn from `seed`.
inline void write_tiny_predictor(const std::filesystem::path& path, std::uint64_t seed) {
  models::MapPredictor net({.channels = {4, 4}, .strides = {2, 2}, .height = 8, .width = 8});
  net.initialize(seed);
  nn::Metadata m;
  predict::write_thresholds(predict::Thresholds{0.2, 0.3}, m);
  models::save_model(path, net, nullptr, m);
}

// A width x height map of observation codes {0, 15, 30, 255}, drawn from `seed`.
inline std::vector<std::uint8_t> random_cells(int width, int height, std::uint32_t seed) {
  static constexpr std::uint8_t kCodes[] = {models::kCellFree, models::kCellUnknown, models::kCellObstacle};
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (auto& c : cells) c = kCodes[rng() % 3];
  cells[rng() % cells.size()] = models::kCellAgent;
  return cells;
}

// Every dequantized probability within one quantization step (1/255) of the local prediction.
inline void expect_close(std::span<const float> service, std::span<const float> local, const std::string& what) {
  ASSERT_EQ(service.size(), local.size()) << what;
  std::size_t bad = 0;
  for (std::size_t i = 0; i < local.size(); ++i) {
    if (std::abs(service[i] - local[i]) > 1.0F / 255.0F) ++bad;
  }
  EXPECT_EQ(bad, 0U) << what << ": cells further than 1/255 from the local Predictor";
}

inline std::vector<float> dequantized(const wire::PredictReply& reply) {
  std::vector<float> p;
  for (std::uint8_t q : reply.probabilities) p.push_back(wire::dequantize_probability(q));
  return p;
}

}  // namespace surveyor::testing
