#pragma once
// The "+pred" planners: a planner run on the paper's synthesised map instead of the observation alone.
// frontier+pred is the cost-utility frontier planner on it; ppo+pred a PPO policy trained with prediction in
// the loop (learner/policy_planner.hpp as the inner planner; its training envs use the same SynthesizedView).
//
// Each step the inner planner gets the planning map of SynthesizedView (synthesized_view.hpp: when the
// predictor runs, and why the agent's neighbours keep their observed value): a predicted free cell is
// walkable and counts as known, a predicted obstacle blocks, and the frontiers and ray utilities are those
// of the synthesised map (only cells the predictor left undecided are still "unknown"). The episode counts
// the decided building cells of that map as exposed (episode.hpp: exposure with prediction).
//
// Where the probabilities come from: a ProbabilitySource (probability_source.hpp): the network in this
// process, or the surveyor-predictor service. When the source has no answer for an observation (the
// service is down or late), that observation's "synthesised" map is the observation itself: the planner
// plans on it without prediction, the episode's exposure is the observed one, the move is counted as
// unpredicted_moves(), and the source is asked again at the next change of the observation.
//
// Fallback. When the inner planner has no move on the synthesised map (no frontier of it is reachable: the
// predictor closed a door with a false wall, the paper's failure case) but the episode goes on, the plain
// frontier planner on the observed map decides the move; such moves are counted as fallback_moves().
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
#include "common/predict/synthesized_view.hpp"

namespace surveyor::predict {

struct PredictedPlannerConfig {
  planning::FrontierConfig frontier;  // the fallback on the observed map (and frontier+pred's planner)
  int predict_every_cells = 1;        // re-run the predictor after this many newly observed cells (>= 1)
};

class PredictedPlanner final : public planning::Planner, public planning::MapSynthesis {
 public:
  using Synthesizer = SynthesizedView::Synthesizer;

  // `label` names the predictor in name(); `use` (optional, shared by the planners of one evaluation) gets
  // this planner's moves and unpredicted moves; `inner` is the planner run on the synthesised map (null:
  // the cost-utility frontier planner with config.frontier, i.e. frontier+pred). Throws
  // std::invalid_argument when predict_every_cells < 1.
  PredictedPlanner(Synthesizer synthesizer, const PredictedPlannerConfig& config, std::string label,
                   std::shared_ptr<PredictionUse> use = {}, std::unique_ptr<planning::Planner> inner = {});
  // Probabilities from `source`, thresholded with `thresholds` (validated) and overlaid with the observation.
  PredictedPlanner(std::shared_ptr<ProbabilitySource> source, const Thresholds& thresholds,
                   const PredictedPlannerConfig& config, std::string label, std::shared_ptr<PredictionUse> use = {},
                   std::unique_ptr<planning::Planner> inner = {});
  // With a Predictor (owned by the planner: one per thread) and its thresholds at each call.
  PredictedPlanner(const std::shared_ptr<Predictor>& predictor, const PredictedPlannerConfig& config, std::string label,
                   std::unique_ptr<planning::Planner> inner = {});

  [[nodiscard]] std::string name() const override;
  void reset() override;
  void seed_episode(std::uint64_t episode) override { inner_->seed_episode(episode); }
  std::optional<int> act(const planning::PlannerInput& input) override;
  // Moves of the fallback on the observed map, plus those the inner planner's own fallback decided.
  [[nodiscard]] std::int64_t fallback_moves() const override { return fallback_moves_ + inner_->fallback_moves(); }
  [[nodiscard]] std::vector<std::int64_t> decisions() const override { return inner_->decisions(); }

  [[nodiscard]] std::span<const std::uint8_t> synthesized(const sim::KnowledgeMap& knowledge) override {
    return view_.synthesized(knowledge);
  }
  [[nodiscard]] std::int64_t predictions() const override { return view_.predictions(); }
  [[nodiscard]] double prediction_seconds() const override { return view_.prediction_seconds(); }
  // Predicted cells next to the agent that the planner treated as unknown (see Safety), since construction.
  [[nodiscard]] std::int64_t masked_neighbours() const { return view_.masked_neighbours(); }
  // Moves planned on the observation alone because the source had no prediction, since construction.
  [[nodiscard]] std::int64_t unpredicted_moves() const { return view_.unpredicted_moves(); }

 private:
  SynthesizedView view_;
  std::string label_;
  std::shared_ptr<PredictionUse> use_;
  int predict_every_cells_;
  std::unique_ptr<planning::Planner> inner_;  // on the synthesised map
  planning::FrontierPlanner fallback_;        // on the observed map
  std::int64_t fallback_moves_ = 0;
};

}  // namespace surveyor::predict
