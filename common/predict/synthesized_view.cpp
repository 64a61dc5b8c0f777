#include "common/predict/synthesized_view.hpp"

#include <chrono>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "common/predict/threshold.hpp"

namespace surveyor::predict {

SynthesizedView::Synthesizer thresholded(std::shared_ptr<ProbabilitySource> source, const Thresholds& thresholds,
                                         const char* who) {
  if (!source) throw std::invalid_argument(fmt::format("{}: no probability source", who));
  validate(thresholds, who);
  return [source = std::move(source), thresholds](std::span<const std::uint8_t> cells, int width,
                                                  int height) -> std::optional<std::vector<std::uint8_t>> {
    std::optional<std::vector<float>> p = source->probabilities(cells, width, height);
    if (!p) return std::nullopt;
    return synthesize(cells, *p, thresholds);
  };
}

SynthesizedView::SynthesizedView(Synthesizer synthesizer, int predict_every_cells, const char* who)
    : synthesizer_(std::move(synthesizer)), predict_every_cells_(predict_every_cells) {
  if (!synthesizer_) throw std::invalid_argument(fmt::format("{}: no predictor", who));
  if (predict_every_cells < 1)
    throw std::invalid_argument(fmt::format("{}: predict_every_cells {} must be >= 1", who, predict_every_cells));
}

void SynthesizedView::reset() {
  cached_for_ = nullptr;
  cached_exposed_ = -1;
  predicted_exposed_ = -1;
  unpredicted_ = false;
}

std::span<const std::uint8_t> SynthesizedView::synthesized(const sim::KnowledgeMap& k) {
  const std::size_t n = static_cast<std::size_t>(k.width()) * static_cast<std::size_t>(k.height());
  const std::span<const std::uint8_t> observed{k.values(), n};
  if (cached_for_ == k.values() && cached_exposed_ == k.exposed_cells() && synthesized_.size() == n)
    return synthesized_;
  const bool fresh = cached_for_ != k.values() || synthesized_.size() != n || predicted_exposed_ < 0;
  if (fresh || k.exposed_cells() - predicted_exposed_ >= predict_every_cells_) {
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<std::vector<std::uint8_t>> syn = synthesizer_(observed, k.width(), k.height());
    if (syn) {
      prediction_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++predictions_;
      if (syn->size() != n) {
        throw std::runtime_error(fmt::format("prediction: the predictor returned {} cells for a {} x {} map",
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

const sim::KnowledgeMap& SynthesizedView::planning_map(const sim::KnowledgeMap& k, Cell agent) {
  const std::span<const std::uint8_t> syn = synthesized(k);
  if (open_.width != k.width() || open_.height != k.height()) {
    open_.width = k.width();
    open_.height = k.height();
    open_.obstacle.assign(syn.size(), 0);
    open_.building.assign(syn.size(), 1);
  }
  plan_ = sim::KnowledgeMap(open_);  // all unknown; reveal what the synthesised map decides
  const auto is_neighbour = [&](int i) {
    const int dx = i % k.width() - agent.x;
    const int dy = i / k.width() - agent.y;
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
    plan_.reveal(idx, cell != sim::kFreeValue);
  }
  return plan_;
}

std::span<const std::uint8_t> SynthesizedView::obstacle_blockers(const sim::KnowledgeMap& knowledge) {
  const std::span<const std::uint8_t> synthesized = this->synthesized(knowledge);
  const std::uint8_t* observed = knowledge.values();
  blockers_.resize(synthesized.size());
  for (std::size_t i = 0; i < synthesized.size(); ++i)
    blockers_[i] = observed[i] == sim::kUnknownValue && synthesized[i] == sim::kObstacleValue ? 1 : 0;
  return blockers_;
}

void SynthesizedView::count_move(PredictionUse* use) {
  unpredicted_moves_ += unpredicted_ ? 1 : 0;
  if (use) use->add({.moves = 1, .unpredicted_moves = unpredicted_ ? 1 : 0});
}

}  // namespace surveyor::predict
