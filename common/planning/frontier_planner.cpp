#include "common/planning/frontier_planner.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace surveyor::planning {

std::string FrontierPlanner::name() const {
  if (config_.mode == FrontierMode::kNearest) return "nearest";
  return fmt::format("frontier({}, lambda={:g})", config_.form == CostUtilityForm::kLinear ? "linear" : "exp", config_.lambda);
}

double FrontierPlanner::score(int utility, int cost) const {
  if (config_.form == CostUtilityForm::kLinear) return utility - config_.lambda * cost;
  return utility * std::exp(-config_.lambda * cost);
}

int FrontierPlanner::utility(const PlannerInput& input, int i) {
  const sim::KnowledgeMap& k = input.knowledge;
  const auto cells = static_cast<std::size_t>(k.width() * k.height());
  if (stamp_.size() != cells) {
    stamp_.assign(cells, 0);
    stamp_value_ = 0;
  }
  if (++stamp_value_ == 0) {  // wrapped: clear so old marks cannot alias
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_value_ = 1;
  }
  int gain = 0;
  const std::uint8_t* v = k.values();
  sim::cast_rays(
      input.rays, i % k.width(), i / k.width(), k.width(), k.height(),
      [v](int c) { return v[c] == sim::kObstacleValue; },
      [&](int c) {
        if (v[c] == sim::kUnknownValue && stamp_[static_cast<std::size_t>(c)] != stamp_value_) {
          stamp_[static_cast<std::size_t>(c)] = stamp_value_;
          ++gain;
        }
      });
  return gain;
}

std::optional<int> FrontierPlanner::act(const PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  field_.compute(k, input.agent);
  int best = -1;
  double best_score = -std::numeric_limits<double>::infinity();
  for (const int i : field_.order()) {  // increasing distance: ties already favour the nearer cell
    // The agent's own cell is never a goal (after sensing it cannot be a frontier anyway, but a
    // predicted map may leave it so).
    if (field_.distance(i) == 0 || !is_frontier(k, i % k.width(), i / k.width())) continue;
    if (config_.mode == FrontierMode::kNearest) {
      best = i;
      break;
    }
    const double s = score(utility(input, i), field_.distance(i));
    if (s > best_score || (s == best_score && i == previous_goal_)) {
      best = i;
      best_score = s;
    }
  }
  previous_goal_ = best;
  if (best < 0) return std::nullopt;
  return field_.first_action_towards(k, Cell{best % k.width(), best / k.width()});
}

}  // namespace surveyor::planning
