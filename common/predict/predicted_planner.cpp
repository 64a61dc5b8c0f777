#include "common/predict/predicted_planner.hpp"

#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace surveyor::predict {

PredictedPlanner::PredictedPlanner(Synthesizer synthesizer, const PredictedPlannerConfig& config, std::string label,
                                   std::shared_ptr<PredictionUse> use, std::unique_ptr<planning::Planner> inner)
    : view_(std::move(synthesizer), config.predict_every_cells, "frontier+pred"),
      label_(std::move(label)),
      use_(std::move(use)),
      predict_every_cells_(config.predict_every_cells),
      inner_(inner ? std::move(inner) : std::make_unique<planning::FrontierPlanner>(config.frontier)),
      fallback_(config.frontier) {}

PredictedPlanner::PredictedPlanner(std::shared_ptr<ProbabilitySource> source, const Thresholds& thresholds,
                                   const PredictedPlannerConfig& config, std::string label,
                                   std::shared_ptr<PredictionUse> use, std::unique_ptr<planning::Planner> inner)
    : PredictedPlanner(thresholded(std::move(source), thresholds, "frontier+pred"), config, std::move(label),
                       std::move(use), std::move(inner)) {}

PredictedPlanner::PredictedPlanner(const std::shared_ptr<Predictor>& predictor, const PredictedPlannerConfig& config,
                                   std::string label, std::unique_ptr<planning::Planner> inner)
    : PredictedPlanner(
          [predictor](std::span<const std::uint8_t> cells, int width,
                      int height) -> std::optional<std::vector<std::uint8_t>> {
            return predictor->synthesize(cells, width, height);  // the predictor's current thresholds
          },
          config, std::move(label), {}, std::move(inner)) {
  if (!predictor) throw std::invalid_argument("frontier+pred: no predictor");
}

std::string PredictedPlanner::name() const {
  // "frontier+pred(frontier(...) on the map ...)", "ppo+pred(ppo (greedy), ... on the map ...)"
  const std::string inner = inner_->name();
  const std::string base = inner.substr(0, inner.find_first_of(" ("));
  return fmt::format("{}+pred({} on the map of predictor {}, predicting every {} new cell{})", base, inner, label_,
                     predict_every_cells_, predict_every_cells_ == 1 ? "" : "s");
}

void PredictedPlanner::reset() {
  inner_->reset();
  fallback_.reset();
  view_.reset();
}

std::optional<int> PredictedPlanner::act(const planning::PlannerInput& input) {
  const sim::KnowledgeMap& plan = view_.planning_map(input.knowledge, input.agent);
  std::optional<int> action = inner_->act(planning::PlannerInput{plan, input.agent, input.rays});
  if (!action) {
    action = fallback_.act(input);
    if (action) ++fallback_moves_;
  }
  if (action) view_.count_move(use_.get());
  return action;
}

}  // namespace surveyor::predict
