#pragma once
// Evaluating and tuning the thresholded predictor on a map set.
//
// Protocol (eval-predictor and the δ tuner): the cost-utility frontier planner explores each map from its
// start; when the exposure first reaches each level (e.g. 0.25, 0.5, 0.75: "mid-exploration" is 0.5) the
// knowledge map is the observation; the predictor's synthesised map is scored against the truth
// (metrics.hpp), counts pooled over the maps of a level.
//
// Tuning criterion (tune_thresholds): δ_free and δ_obstacle act on disjoint cells (p <= (1 - δ_free) / 2 vs
// p >= (1 + δ_obstacle) / 2), so each is tuned alone: the smallest δ on the grid (the most cells decided)
// whose decisions on the unobserved building cells of the tuning observations are right at least
// `target_precision` of the time. If no δ on the grid reaches it, the most precise one is taken and
// `met` is false.
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/predict/dataset.hpp"
#include "common/predict/metrics.hpp"
#include "common/predict/predictor.hpp"

namespace surveyor::predict {

struct LevelSamples {
  double level = 0.0;
  std::vector<Sample> samples;  // one per map that reached the level
};

// frontier_snapshots of every map, grouped by level (threads: maps split over this many threads).
[[nodiscard]] std::vector<LevelSamples> level_samples(const std::vector<Map>& maps, std::span<const double> levels,
                                                      const sim::EnvConfig& config, int threads = 1);

// P(obstacle) per cell for every sample ([sample][height * width] of its map), consecutive samples of the
// same map size batched up to `batch`.
[[nodiscard]] std::vector<std::vector<float>> predict_samples(models::MapPredictor& model, const std::vector<Map>& maps,
                                                              const std::vector<Sample>& samples, int batch = 16);

// The synthesised maps' counts for one set of thresholds.
[[nodiscard]] PredictionCounts count_predictions(const std::vector<Map>& maps, const std::vector<Sample>& samples,
                                                 const std::vector<std::vector<float>>& probabilities,
                                                 const Thresholds& t);

struct TuneConfig {
  double target_precision = 0.95;  // required precision of each class's decisions on unobserved cells
  std::vector<double> grid{0.0,  0.1, 0.2,  0.3,  0.4,  0.5,  0.6,  0.7,   0.8,
                           0.85, 0.9, 0.93, 0.95, 0.97, 0.98, 0.99, 0.995, 0.999};
};

struct TuneResult {
  Thresholds thresholds;
  bool met = false;      // both classes reached the target precision
  nlohmann::json table;  // per class and δ: decided unobserved cells, precision
};

// Throws std::invalid_argument when the grid is empty, holds a δ outside [0, 1] or the target is not in (0, 1].
[[nodiscard]] TuneResult tune_thresholds(const std::vector<Map>& maps, const std::vector<Sample>& samples,
                                         const std::vector<std::vector<float>>& probabilities,
                                         const TuneConfig& config);

}  // namespace surveyor::predict
