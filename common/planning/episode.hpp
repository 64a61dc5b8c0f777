#pragma once
// Runs one planner on one map until the episode ends, recording what the evaluation reports.
//
// Exposure with prediction (the paper's "+pred" planners). A planner that also implements MapSynthesis
// plans on a synthesised map (observed cells overlaid on the thresholded prediction). For such a planner
// the episode's exposure after reset and after every step is
//     E_pred = building cells decided (free or obstacle) in the synthesised map of the current knowledge
//              / building cells,
// i.e. the observed cells plus the cells the predictor decides at that step with its δs; the target is
// checked on E_pred (success as soon as E_pred >= target within max_steps). Observed cells are always
// decided, so E_pred >= the observed exposure and an episode never ends later than the simulator would
// end it. For every planner the episode scores the final map (the synthesised map for +pred planners,
// the knowledge map otherwise) against the truth over the building cells (MapScore).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/planning/planner.hpp"
#include "common/sim/mapping_env.hpp"

namespace surveyor::planning {

// Implemented by the planners that run a map predictor (common/predict/), for the evaluation's cost report.
class PredictionCost {
 public:
  PredictionCost() = default;
  PredictionCost(const PredictionCost&) = delete;
  PredictionCost& operator=(const PredictionCost&) = delete;
  virtual ~PredictionCost() = default;
  // Predictor runs and the wall time they took since construction.
  [[nodiscard]] virtual std::int64_t predictions() const = 0;
  [[nodiscard]] virtual double prediction_seconds() const = 0;
};

// Implemented by the planners that plan on predicted cells (common/predict/predicted_planner.hpp).
class MapSynthesis : public PredictionCost {
 public:
  // The synthesised map of `knowledge`: [height * width] cell codes (free 0, unknown 15, obstacle 30), with
  // every observed cell as observed. Valid until the next call or reset().
  [[nodiscard]] virtual std::span<const std::uint8_t> synthesized(const sim::KnowledgeMap& knowledge) = 0;
};

// A final map against the truth, over the building cells. A decided cell is free or obstacle (not unknown).
struct MapScore {
  int building_cells = 0;
  int decided = 0;  // decided building cells
  int correct = 0;  // decided building cells whose class is the true one
  int free_decided = 0;
  int free_correct = 0;  // decided free and truly free
  int obstacle_decided = 0;
  int obstacle_correct = 0;  // decided obstacle and truly an obstacle

  // correct / decided (1 when nothing is decided): how much of what the map claims is true.
  [[nodiscard]] double accuracy() const { return decided > 0 ? static_cast<double>(correct) / decided : 1.0; }
  [[nodiscard]] double free_accuracy() const {
    return free_decided > 0 ? static_cast<double>(free_correct) / free_decided : 1.0;
  }
  [[nodiscard]] double obstacle_accuracy() const {
    return obstacle_decided > 0 ? static_cast<double>(obstacle_correct) / obstacle_decided : 1.0;
  }
};

// Scores `cells` (cell codes, [height * width]) against `truth`. Throws std::invalid_argument on a size
// mismatch.
[[nodiscard]] MapScore score_map(const Map& truth, std::span<const std::uint8_t> cells);
// Decided building cells of `cells` / building cells of `truth`.
[[nodiscard]] double decided_fraction(const Map& truth, std::span<const std::uint8_t> cells);

struct EpisodeRecord {
  std::string map_id;
  int steps = 0;         // steps taken (collisions included)
  bool success = false;  // target exposure reached within max_steps
  bool gave_up = false;  // the planner had nothing left to explore before the end
  int collisions = 0;
  int fallback_moves = 0;             // moves the planner's fallback decided (Planner::fallback_moves)
  std::vector<int> decisions;         // per action, the decisions of the episode (Planner::decisions; often empty)
  double final_exposure = 0.0;        // the exposure the target is checked on (with prediction for +pred planners)
  std::vector<float> exposure_curve;  // that exposure after reset and after every step: [steps + 1]
  std::vector<Cell> path;             // agent cells, start first: [steps + 1]
  double decision_seconds = 0.0;      // total wall time spent inside the planner (its predictor included)
  std::vector<std::uint8_t> final_knowledge;  // the knowledge map at the end: [height * width]
  // Prediction (+pred planners only; otherwise prediction = false, observed = final_exposure).
  bool prediction = false;
  double final_observed_exposure = 0.0;  // observed cells only
  // Predictor runs during the episode and their wall time (part of decision_seconds), for every planner that
  // runs one (PredictionCost: the +pred planners and frontier+prior); 0 otherwise.
  std::int64_t predictions = 0;
  double prediction_seconds = 0.0;
  MapScore map_score;  // the final map (synthesised for +pred) against the truth
};

EpisodeRecord run_episode(Planner& planner, const Map& map, const sim::EnvConfig& config);

}  // namespace surveyor::planning
