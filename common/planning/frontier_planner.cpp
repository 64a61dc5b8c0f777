#include "common/planning/frontier_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace surveyor::planning {

std::string FrontierPlanner::name() const {
  if (config_.mode == FrontierMode::kNearest) return "nearest";
  static constexpr const char* kForms[] = {"linear", "exp", "rate"};
  return fmt::format("frontier({}, lambda={:g}{})", kForms[static_cast<int>(config_.form)], config_.lambda,
                     config_.all_cells ? ", all cells" : "");
}

double FrontierPlanner::score(int utility, int cost) const {
  switch (config_.form) {
    case CostUtilityForm::kLinear: return utility - config_.lambda * cost;
    case CostUtilityForm::kExp: return utility * std::exp(-config_.lambda * cost);
    case CostUtilityForm::kRate: return utility / (cost + config_.lambda);
  }
  return 0.0;
}

void FrontierPlanner::begin_count(const sim::KnowledgeMap& k) {
  const auto cells = static_cast<std::size_t>(k.width() * k.height());
  if (stamp_.size() != cells) {
    stamp_.assign(cells, 0);
    stamp_value_ = 0;
  }
  if (++stamp_value_ == 0) {  // wrapped: clear so old marks cannot alias
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stamp_value_ = 1;
  }
}

int FrontierPlanner::count_from(const PlannerInput& input, int i) {
  const sim::KnowledgeMap& k = input.knowledge;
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

int FrontierPlanner::utility(const PlannerInput& input, int i) {
  begin_count(input.knowledge);
  return count_from(input, i);
}

int FrontierPlanner::path_utility(const PlannerInput& input, int goal) {
  const sim::KnowledgeMap& k = input.knowledge;
  field_.path_from_goal(k, Cell{goal % k.width(), goal / k.width()}, path_);
  begin_count(k);
  int gain = 0;
  for (const int c : path_) gain += count_from(input, c);
  return gain;
}

std::optional<int> FrontierPlanner::act(const PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  field_.compute(k, input.agent);
  if (config_.commit && previous_goal_ >= 0 && field_.distance(previous_goal_) > 0 &&
      utility(input, previous_goal_) > 0) {
    return field_.first_action_towards(k, Cell{previous_goal_ % k.width(), previous_goal_ / k.width()});
  }
  int best = -1;
  candidates_.clear();
  double best_score = -std::numeric_limits<double>::infinity();
  for (const int i : field_.order()) {  // increasing distance: ties already favour the nearer cell
    // The agent's own cell is never a goal (after sensing it cannot be a frontier anyway, but a
    // predicted map may leave it so).
    if (field_.distance(i) == 0) continue;
    const bool frontier = is_frontier(k, i % k.width(), i / k.width());
    if (!frontier && !(config_.all_cells && config_.mode == FrontierMode::kCostUtility)) continue;
    if (config_.mode == FrontierMode::kNearest) {
      best = i;
      break;
    }
    const int u = utility(input, i);
    if (u == 0) continue;
    const double s = score(u, field_.distance(i));
    candidates_.push_back(Candidate{s, i});
    if (s > best_score || (s == best_score && i == previous_goal_)) {
      best = i;
      best_score = s;
    }
  }
  if (config_.path_gain_top_k > 0 && candidates_.size() > 1) {
    // Re-rank the best few by what the whole path would expose, not just its end cell.
    const auto k_top = std::min<std::size_t>(static_cast<std::size_t>(config_.path_gain_top_k), candidates_.size());
    std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(k_top), candidates_.end(),
                      [](const Candidate& a, const Candidate& b) {
                        return a.score > b.score || (a.score == b.score && a.cell < b.cell);
                      });
    best_score = -std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < k_top; ++c) {
      const int i = candidates_[c].cell;
      const double s = score(path_utility(input, i), field_.distance(i));
      if (s > best_score || (s == best_score && i == previous_goal_)) {
        best = i;
        best_score = s;
      }
    }
  }
  previous_goal_ = best;
  if (best < 0) return std::nullopt;
  return field_.first_action_towards(k, Cell{best % k.width(), best / k.width()});
}

}  // namespace surveyor::planning
