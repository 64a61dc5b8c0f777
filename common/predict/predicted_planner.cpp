#include "common/predict/predicted_planner.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "common/predict/threshold.hpp"

namespace surveyor::predict {

PredictedFrontierPlanner::PredictedFrontierPlanner(Synthesizer synthesizer, const PredictedPlannerConfig& config,
                                                   std::string label, std::shared_ptr<PredictionUse> use)
    : synthesizer_(std::move(synthesizer)),
      config_(config),
      label_(std::move(label)),
      use_(std::move(use)),
      planner_(config.frontier),
      fallback_(config.frontier) {
  if (!synthesizer_) throw std::invalid_argument("frontier+pred: no predictor");
  if (config_.predict_every_cells < 1) {
    throw std::invalid_argument(
        fmt::format("frontier+pred: predict_every_cells {} must be >= 1", config_.predict_every_cells));
  }
}

namespace {
PredictedFrontierPlanner::Synthesizer synthesizer_of(std::shared_ptr<ProbabilitySource> source,
                                                     const Thresholds& thresholds) {
  if (!source) throw std::invalid_argument("frontier+pred: no probability source");
  validate(thresholds, "frontier+pred");
  return [source = std::move(source), thresholds](std::span<const std::uint8_t> cells, int width,
                                                  int height) -> std::optional<std::vector<std::uint8_t>> {
    std::optional<std::vector<float>> p = source->probabilities(cells, width, height);
    if (!p) return std::nullopt;
    return synthesize(cells, *p, thresholds);
  };
}
}  // namespace

PredictedFrontierPlanner::PredictedFrontierPlanner(std::shared_ptr<ProbabilitySource> source,
                                                   const Thresholds& thresholds, const PredictedPlannerConfig& config,
                                                   std::string label, std::shared_ptr<PredictionUse> use)
    : PredictedFrontierPlanner(synthesizer_of(std::move(source), thresholds), config, std::move(label),
                               std::move(use)) {}

PredictedFrontierPlanner::PredictedFrontierPlanner(const std::shared_ptr<Predictor>& predictor,
                                                   const PredictedPlannerConfig& config, std::string label)
    : PredictedFrontierPlanner(
          [predictor](std::span<const std::uint8_t> cells, int width,
                      int height) -> std::optional<std::vector<std::uint8_t>> {
            return predictor->synthesize(cells, width, height);  // the predictor's current thresholds
          },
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
  unpredicted_ = false;
}

std::span<const std::uint8_t> PredictedFrontierPlanner::synthesized(const sim::KnowledgeMap& k) {
  const std::size_t n = static_cast<std::size_t>(k.width()) * static_cast<std::size_t>(k.height());
  const std::span<const std::uint8_t> observed{k.values(), n};
  if (cached_for_ == k.values() && cached_exposed_ == k.exposed_cells() && synthesized_.size() == n)
    return synthesized_;
  const bool fresh = cached_for_ != k.values() || synthesized_.size() != n || predicted_exposed_ < 0;
  if (fresh || k.exposed_cells() - predicted_exposed_ >= config_.predict_every_cells) {
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<std::vector<std::uint8_t>> syn = synthesizer_(observed, k.width(), k.height());
    if (syn) {
      prediction_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++predictions_;
      if (syn->size() != n) {
        throw std::runtime_error(fmt::format("frontier+pred: the predictor returned {} cells for a {} x {} map",
                                             syn->size(), k.width(), k.height()));
      }
      synthesized_ = std::move(*syn);
      predicted_exposed_ = k.exposed_cells();
      unpredicted_ = false;
    } else {  // no prediction for this observation: plan on it alone, ask again at the next change
      synthesized_.assign(observed.begin(), observed.end());
      predicted_exposed_ = -1;
      unpredicted_ = true;
    }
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
  std::optional<int> action = planner_.act(planning::PlannerInput{plan, input.agent, input.rays});
  if (!action) {
    action = fallback_.act(input);
    if (action) ++fallback_moves_;
  }
  if (action) {
    const bool unpredicted = unpredicted_;
    unpredicted_moves_ += unpredicted ? 1 : 0;
    if (use_) use_->add({.moves = 1, .unpredicted_moves = unpredicted ? 1 : 0});
  }
  return action;
}

}  // namespace surveyor::predict
