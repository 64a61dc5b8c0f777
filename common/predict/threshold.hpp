#pragma once
// The paper's thresholding function f_threshold and the overlay that synthesises the predicted map:
//
//   f_threshold(p) = free      if p <= (1 - delta_free) / 2
//                    obstacle  if p >= (1 + delta_obstacle) / 2
//                    unknown   otherwise
//
// with p = P(obstacle) from the map predictor and delta_free, delta_obstacle in [0, 1] the two confidence
// levels (delta = 0: threshold at 0.5, every cell decided; delta -> 1: only certain cells decided). The
// synthesised map is the thresholded prediction with every observed cell overlaid on it, so an observed
// cell is never overruled by the network. Cells use the observation codes of common/models/map_predictor.hpp
// (free 0, unknown 15, obstacle 30, agent 255).
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "common/nn/io/safetensors.hpp"

namespace surveyor::predict {

struct Thresholds {
  double delta_free = 0.93;      // confidence level for free cells (the paper's D1 value until tuned)
  double delta_obstacle = 0.95;  // confidence level for obstacle cells

  // p at or below which a cell is free, and at or above which it is an obstacle.
  [[nodiscard]] double free_at_most() const { return (1.0 - delta_free) / 2.0; }
  [[nodiscard]] double obstacle_at_least() const { return (1.0 + delta_obstacle) / 2.0; }
};

// Throws std::invalid_argument naming `source` and the field (delta_free / delta_obstacle) when a value
// is not a finite number in [0, 1].
void validate(const Thresholds& thresholds, std::string_view source);

// f_threshold for one probability: models::kCellFree, kCellObstacle or kCellUnknown.
[[nodiscard]] std::uint8_t threshold_cell(float p, const Thresholds& thresholds);
// f_threshold for every cell; `out` has the size of `probabilities`.
void threshold(std::span<const float> probabilities, const Thresholds& thresholds, std::span<std::uint8_t> out);
// Overlays the observation on a thresholded map: every cell the observation knows (free, obstacle or the
// agent) replaces the prediction. Throws std::invalid_argument on a size mismatch.
void overlay(std::span<const std::uint8_t> observed, std::span<std::uint8_t> map);
// threshold then overlay: the paper's synthesised map, the same size as the observation.
[[nodiscard]] std::vector<std::uint8_t> synthesize(std::span<const std::uint8_t> observed,
                                                   std::span<const float> probabilities, const Thresholds& thresholds);

// Checkpoint metadata: "predictor.delta_free" and "predictor.delta_obstacle" (decimal text).
void write_thresholds(const Thresholds& thresholds, nn::Metadata& metadata);
[[nodiscard]] bool has_thresholds(const nn::Metadata& metadata);
// Throws std::runtime_error naming `source` and the key when a key is missing or its value is not a valid δ.
[[nodiscard]] Thresholds read_thresholds(const nn::Metadata& metadata, std::string_view source);

}  // namespace surveyor::predict
