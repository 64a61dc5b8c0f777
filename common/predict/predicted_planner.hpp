#pragma once
// frontier+pred: the cost-utility frontier planner on the paper's synthesised map.
//
// Each step the planner takes the synthesised map of the knowledge (the thresholded prediction with every
// observed cell overlaid, predictor.hpp) and runs the same FrontierPlanner on it: a predicted free cell is
// walkable and counts as known, a predicted obstacle blocks, and the frontiers and ray utilities are those
// of the synthesised map (only cells the predictor left undecided are still "unknown"). The episode counts
// the decided building cells of that map as exposed (episode.hpp: exposure with prediction).
//
// When the predictor runs: whenever at least `predict_every_cells` building cells were revealed since its
// last run (1, the default: every time the observation changed; a step that reveals nothing leaves the
// network's input and so its output unchanged). Between runs the synthesised map is the last prediction
// with the current observation overlaid.
//
// Safety. Moves are judged on the true map by the simulator, and a predicted free cell may be a wall, so
// the planner never lets a move depend on a prediction: the agent's 8 neighbours keep their observed value
// in the map it plans on (an unobserved neighbour stays unknown, so it is neither walkable nor a corner a
// diagonal may cut). The first step of every path therefore runs over observed free cells and cannot
// collide. (With the paper's 16-ray sensor all 8 neighbours are observed after every sweep, so this
// changes nothing there; it matters for sparser sensors.) Further steps of a path may cross predicted
// cells, but the planner replans every step on the newer observation.
//
// Where the probabilities come from: a ProbabilitySource (probability_source.hpp): the network in this
// process, or the surveyor-predictor service. When the source has no answer for an observation (the
// service is down or late), that observation's "synthesised" map is the observation itself: the planner
// plans on it without prediction (the plain cost-utility planner's view), the episode's exposure is the
// observed one, the move is counted as unpredicted_moves(), and the source is asked again at the next
// change of the observation.
//
// Fallback. When no frontier of the synthesised map is reachable (the predictor closed a door with a false
// wall, the paper's failure case) but the episode goes on, the plain frontier planner on the observed map
// decides the move; such moves are counted as fallback_moves().
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/planning/episode.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/predict/predictor.hpp"
#include "common/predict/probability_source.hpp"

namespace surveyor::predict {

struct PredictedPlannerConfig {
  planning::FrontierConfig frontier;  // the cost-utility planner run on the synthesised map (and the fallback)
  int predict_every_cells = 1;        // re-run the predictor after this many newly observed cells (>= 1)
};

class PredictedFrontierPlanner final : public planning::Planner, public planning::MapSynthesis {
 public:
  // The synthesised map of an observation (cells, width, height), or nullopt when there is no prediction
  // for it (then the planner plans on the observation): Predictor::synthesize, or a fake in tests.
  using Synthesizer = std::function<std::optional<std::vector<std::uint8_t>>(std::span<const std::uint8_t>, int, int)>;

  // `label` names the predictor in name(); `use` (optional, shared by the planners of one evaluation) gets
  // this planner's moves and unpredicted moves. Throws std::invalid_argument when predict_every_cells < 1.
  PredictedFrontierPlanner(Synthesizer synthesizer, const PredictedPlannerConfig& config, std::string label,
                           std::shared_ptr<PredictionUse> use = {});
  // Probabilities from `source`, thresholded with `thresholds` (validated) and overlaid with the observation.
  PredictedFrontierPlanner(std::shared_ptr<ProbabilitySource> source, const Thresholds& thresholds,
                           const PredictedPlannerConfig& config, std::string label,
                           std::shared_ptr<PredictionUse> use = {});
  // With a Predictor (owned by the planner: one per thread) and its thresholds at each call.
  PredictedFrontierPlanner(const std::shared_ptr<Predictor>& predictor, const PredictedPlannerConfig& config,
                           std::string label);

  [[nodiscard]] std::string name() const override;
  void reset() override;
  std::optional<int> act(const planning::PlannerInput& input) override;
  [[nodiscard]] std::int64_t fallback_moves() const override { return fallback_moves_; }

  [[nodiscard]] std::span<const std::uint8_t> synthesized(const sim::KnowledgeMap& knowledge) override;
  [[nodiscard]] std::int64_t predictions() const override { return predictions_; }
  [[nodiscard]] double prediction_seconds() const override { return prediction_seconds_; }
  // Predicted cells next to the agent that the planner treated as unknown (see Safety), since construction.
  [[nodiscard]] std::int64_t masked_neighbours() const { return masked_neighbours_; }
  // Moves planned on the observation alone because the source had no prediction, since construction.
  [[nodiscard]] std::int64_t unpredicted_moves() const { return unpredicted_moves_; }

 private:
  Synthesizer synthesizer_;
  PredictedPlannerConfig config_;
  std::string label_;
  std::shared_ptr<PredictionUse> use_;
  planning::FrontierPlanner planner_;   // on the synthesised map
  planning::FrontierPlanner fallback_;  // on the observed map
  std::vector<std::uint8_t> synthesized_;
  const std::uint8_t* cached_for_ = nullptr;  // knowledge the synthesis is of (values(), exposed_cells())
  int cached_exposed_ = -1;
  int predicted_exposed_ = -1;  // exposed_cells() at the last predictor run (-1: none, or it had no answer)
  bool unpredicted_ = false;    // the current synthesised map is the observation alone (no answer)
  Map open_;                    // all-building, all-free map of the current size (to build KnowledgeMaps)
  std::int64_t predictions_ = 0;
  double prediction_seconds_ = 0.0;
  std::int64_t fallback_moves_ = 0;
  std::int64_t masked_neighbours_ = 0;
  std::int64_t unpredicted_moves_ = 0;
};

}  // namespace surveyor::predict
