#include "common/predict/predicted_planner.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "common/predict/threshold.hpp"

namespace surveyor::predict {

PredictedFrontierPlanner::PredictedFrontierPlanner(Synthesizer synthesizer, const PredictedPlannerConfig& config,
                                                   std::string label)
    : synthesizer_(std::move(synthesizer)),
      config_(config),
      label_(std::move(label)),
      planner_(config.frontier),
      fallback_(config.frontier) {
  if (!synthesizer_) throw std::invalid_argument("frontier+pred: no predictor");
  if (config_.predict_every_cells < 1) {
    throw std::invalid_argument(
        fmt::format("frontier+pred: predict_every_cells {} must be >= 1", config_.predict_every_cells));
  }
}

PredictedFrontierPlanner::PredictedFrontierPlanner(const std::shared_ptr<Predictor>& predictor,
                                                   const PredictedPlannerConfig& config, std::string label)
    : PredictedFrontierPlanner([predictor](std::span<const std::uint8_t> cells, int width,
                                           int height) { return predictor->synthesize(cells, width, height); },
                               config, std::move(label)) {
  if (!predictor) throw std::invalid_argument("frontier+pred: no predictor");
}

std::string PredictedFrontierPlanner::name() const {
  return fmt::format("frontier+pred({} on the map of predictor {}, predicting every {} new cell{})", planner_.name(),
                     label_, config_.predict_every_cells, config_.predict_every_cells == 1 ? "" : "s");
}

void PredictedFrontierPlanner::reset() {
  planner_.reset();
  fallback_.reset();
  cached_for_ = nullptr;
  cached_exposed_ = -1;
  predicted_exposed_ = -1;
}

std::span<const std::uint8_t> PredictedFrontierPlanner::synthesized(const sim::KnowledgeMap& k) {
  const std::size_t n = static_cast<std::size_t>(k.width()) * static_cast<std::size_t>(k.height());
  const std::span<const std::uint8_t> observed{k.values(), n};
  if (cached_for_ == k.values() && cached_exposed_ == k.exposed_cells() && synthesized_.size() == n)
    return synthesized_;
  const bool fresh = cached_for_ != k.values() || synthesized_.size() != n || predicted_exposed_ < 0;
  if (fresh || k.exposed_cells() - predicted_exposed_ >= config_.predict_every_cells) {
    const auto t0 = std::chrono::steady_clock::now();
    synthesized_ = synthesizer_(observed, k.width(), k.height());
    prediction_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++predictions_;
    if (synthesized_.size() != n) {
      throw std::runtime_error(fmt::format("frontier+pred: the predictor returned {} cells for a {} x {} map",
                                           synthesized_.size(), k.width(), k.height()));
    }
    predicted_exposed_ = k.exposed_cells();
  } else {
    overlay(observed, synthesized_);  // the last prediction under the current observation
  }
  cached_for_ = k.values();
  cached_exposed_ = k.exposed_cells();
  return synthesized_;
}

std::optional<int> PredictedFrontierPlanner::act(const planning::PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  const std::span<const std::uint8_t> syn = synthesized(k);
  if (open_.width != k.width() || open_.height != k.height()) {
    open_.width = k.width();
    open_.height = k.height();
    open_.obstacle.assign(syn.size(), 0);
    open_.building.assign(syn.size(), 1);
  }
  sim::KnowledgeMap plan(open_);  // all unknown; reveal what the synthesised map decides
  const auto is_neighbour = [&](int i) {
    const int dx = i % k.width() - input.agent.x;
    const int dy = i / k.width() - input.agent.y;
    return dx >= -1 && dx <= 1 && dy >= -1 && dy <= 1;
  };
  for (std::size_t i = 0; i < syn.size(); ++i) {
    const auto cell = syn[i];
    if (cell == sim::kUnknownValue) continue;
    const int idx = static_cast<int>(i);
    if (k.is_unknown(idx) && is_neighbour(idx)) {  // a predicted cell next to the agent: not trusted
      ++masked_neighbours_;
      continue;
    }
    plan.reveal(idx, cell != sim::kFreeValue);
  }
  if (const auto action = planner_.act(planning::PlannerInput{plan, input.agent, input.rays})) return action;
  const auto action = fallback_.act(input);
  if (action) ++fallback_moves_;
  return action;
}

}  // namespace surveyor::predict
