#include "common/predict/prior_gain_planner.hpp"

#include <utility>

#include <fmt/format.h>

namespace surveyor::predict {

PriorGainPlanner::PriorGainPlanner(SynthesizedView::Synthesizer synthesizer, const planning::FrontierConfig& frontier,
                                   int predict_every_cells, std::string label, std::shared_ptr<PredictionUse> use,
                                   std::unique_ptr<planning::Planner> inner)
    : view_(std::move(synthesizer), predict_every_cells, "frontier+prior"),
      planner_(inner ? std::move(inner) : std::make_unique<planning::FrontierPlanner>(frontier)),
      label_(std::move(label)),
      predict_every_cells_(predict_every_cells),
      use_(std::move(use)) {}

PriorGainPlanner::PriorGainPlanner(std::shared_ptr<ProbabilitySource> source, const Thresholds& thresholds,
                                   const planning::FrontierConfig& frontier, int predict_every_cells, std::string label,
                                   std::shared_ptr<PredictionUse> use, std::unique_ptr<planning::Planner> inner)
    : PriorGainPlanner(thresholded(std::move(source), thresholds, "frontier+prior"), frontier, predict_every_cells,
                       std::move(label), std::move(use), std::move(inner)) {}

std::string PriorGainPlanner::name() const {
  // "frontier+prior(frontier(...), rays stopped by ...)", "ppo+prior(ppo (greedy), ..., rays stopped by ...)"
  const std::string inner = planner_->name();
  return fmt::format("{}+prior({}, rays stopped by the predicted obstacles of {}, predicting every {} new cell{})",
                     inner.substr(0, inner.find_first_of(" (")), inner, label_, predict_every_cells_,
                     predict_every_cells_ == 1 ? "" : "s");
}

void PriorGainPlanner::reset() {
  planner_->reset();
  view_.reset();
  blockers_ = {};
}

std::optional<int> PriorGainPlanner::act(const planning::PlannerInput& input) {
  blockers_ = view_.obstacle_blockers(input.knowledge);
  const std::optional<int> action =
      planner_->act(planning::PlannerInput{input.knowledge, input.agent, input.rays, blockers_});
  if (action) view_.count_move(use_.get());
  return action;
}

}  // namespace surveyor::predict
