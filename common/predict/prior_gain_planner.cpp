#include "common/predict/prior_gain_planner.hpp"

#include <utility>

#include <fmt/format.h>

namespace surveyor::predict {

PriorGainPlanner::PriorGainPlanner(SynthesizedView::Synthesizer synthesizer, const planning::FrontierConfig& frontier,
                                   int predict_every_cells, std::string label, std::shared_ptr<PredictionUse> use)
    : view_(std::move(synthesizer), predict_every_cells, "frontier+prior"),
      planner_(frontier),
      label_(std::move(label)),
      predict_every_cells_(predict_every_cells),
      use_(std::move(use)) {}

PriorGainPlanner::PriorGainPlanner(std::shared_ptr<ProbabilitySource> source, const Thresholds& thresholds,
                                   const planning::FrontierConfig& frontier, int predict_every_cells, std::string label,
                                   std::shared_ptr<PredictionUse> use)
    : PriorGainPlanner(thresholded(std::move(source), thresholds, "frontier+prior"), frontier, predict_every_cells,
                       std::move(label), std::move(use)) {}

std::string PriorGainPlanner::name() const {
  // "frontier+prior(frontier(...), rays stopped by the predicted obstacles of ...)"
  return fmt::format(
      "frontier+prior({}, rays stopped by the predicted obstacles of {}, predicting every {} new cell{})",
      planner_.name(), label_, predict_every_cells_, predict_every_cells_ == 1 ? "" : "s");
}

void PriorGainPlanner::reset() {
  planner_.reset();
  view_.reset();
}

std::optional<int> PriorGainPlanner::act(const planning::PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  const std::span<const std::uint8_t> synthesized = view_.synthesized(k);
  const std::uint8_t* observed = k.values();
  blockers_.resize(synthesized.size());
  for (std::size_t i = 0; i < synthesized.size(); ++i)
    blockers_[i] = observed[i] == sim::kUnknownValue && synthesized[i] == sim::kObstacleValue ? 1 : 0;
  const std::optional<int> action = planner_.act(planning::PlannerInput{k, input.agent, input.rays, blockers_});
  if (action) view_.count_move(use_.get());
  return action;
}

}  // namespace surveyor::predict
