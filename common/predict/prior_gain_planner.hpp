#pragma once
// frontier+prior: the cost-utility frontier planner on the observed map, with the map predictor as a layout
// prior for its gain estimates only. The planner's rays count the unknown cells a viewpoint would expose; on
// the observation alone they pass through every unknown cell, so a viewpoint that faces the back of an unseen
// wall is credited with the room behind it. Here an unknown cell the predictor decides is an obstacle (at
// delta_obstacle; delta_free plays no part) stops the rays, as a known obstacle does
// (PlannerInput::view_blockers). The predictor runs as for frontier+pred (SynthesizedView).
//
// Unlike frontier+pred nothing predicted counts as explored: paths run over observed free cells, frontiers
// are the observed ones, and the episode's exposure is the observed exposure (this planner is not a
// MapSynthesis). Its result is therefore the frontier planner's task, measured the same way, with a better
// guess of what each move reveals. When the source has no answer (the service is down or late) the step is
// planned without blockers, as the plain frontier planner, and counted (unpredicted_moves).
//
// With an inner planner (ppo+pred of a policy trained with prediction_as_prior: a goal policy whose goals are
// ranked by the frontier planner) that planner is given the observation and the blockers instead.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "common/planning/episode.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/predict/probability_source.hpp"
#include "common/predict/synthesized_view.hpp"
#include "common/predict/threshold.hpp"

namespace surveyor::predict {

class PriorGainPlanner final : public planning::Planner, public planning::PredictionCost {
 public:
  // `label` names the predictor in name(); `use` (optional, shared by the planners of one evaluation) gets
  // this planner's moves and unpredicted moves; `inner` (optional) replaces the frontier planner made from
  // `frontier`. Throws std::invalid_argument for an empty synthesizer, predict_every_cells < 1 or a bad
  // frontier config.
  PriorGainPlanner(SynthesizedView::Synthesizer synthesizer, const planning::FrontierConfig& frontier,
                   int predict_every_cells, std::string label, std::shared_ptr<PredictionUse> use = {},
                   std::unique_ptr<planning::Planner> inner = {});
  // Probabilities from `source`, thresholded with `thresholds` (validated).
  PriorGainPlanner(std::shared_ptr<ProbabilitySource> source, const Thresholds& thresholds,
                   const planning::FrontierConfig& frontier, int predict_every_cells, std::string label,
                   std::shared_ptr<PredictionUse> use = {}, std::unique_ptr<planning::Planner> inner = {});

  [[nodiscard]] std::string name() const override;
  void reset() override;
  void seed_episode(std::uint64_t episode) override { planner_->seed_episode(episode); }
  std::optional<int> act(const planning::PlannerInput& input) override;
  [[nodiscard]] std::int64_t predictions() const override { return view_.predictions(); }
  [[nodiscard]] double prediction_seconds() const override { return view_.prediction_seconds(); }
  // The inner planner's (ppo+prior: the policy's frontier fallback and goal decisions).
  [[nodiscard]] std::int64_t fallback_moves() const override { return planner_->fallback_moves(); }
  [[nodiscard]] std::vector<std::int64_t> decisions() const override { return planner_->decisions(); }
  // Moves planned without blockers because the source had no prediction, since construction.
  [[nodiscard]] std::int64_t unpredicted_moves() const { return view_.unpredicted_moves(); }
  // The blockers of the last act(): nonzero for an unknown cell predicted to be an obstacle.
  [[nodiscard]] std::span<const std::uint8_t> blockers() const { return blockers_; }

 private:
  SynthesizedView view_;
  std::unique_ptr<planning::Planner> planner_;
  std::string label_;
  int predict_every_cells_;
  std::shared_ptr<PredictionUse> use_;
  std::span<const std::uint8_t> blockers_;
};

}  // namespace surveyor::predict
