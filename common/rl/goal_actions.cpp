#include "common/rl/goal_actions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::rl {

void validate_goal_action_config(const GoalActionConfig& config) {
  if (config.max_moves < 0 || config.max_moves > 400)
    throw std::invalid_argument(fmt::format("goal actions: max_moves = {} must be in 0..400", config.max_moves));
  if (!config.lambdas.empty() && config.lambdas.size() != kGoalActions - 1)
    throw std::invalid_argument(fmt::format("goal actions: {} planner lambdas given, planner actions take {}",
                                            config.lambdas.size(), kGoalActions - 1));
  for (const double lambda : config.lambdas) {
    if (!(lambda >= 0.0 && std::isfinite(lambda)))
      throw std::invalid_argument(fmt::format("goal actions: planner lambda {} must be finite and >= 0", lambda));
  }
}

GoalActions::GoalActions(const GoalActionConfig& config) : config_(config), ranker_(config.ranking) {
  validate_goal_action_config(config);
}

void GoalActions::use_planner(int action) {
  if (!config_.planner_actions()) return;
  if (action == 0) {
    ranker_.set_cost_weights(config_.ranking.lambda, config_.ranking.end_lambda);
  } else {
    ranker_.set_cost_weights(config_.lambdas[static_cast<std::size_t>(action - 1)], -1.0);
  }
}

std::vector<int> GoalActions::rank(const planning::PlannerInput& input) {
  return ranker_.ranked_goals(input, config_.planner_actions() ? 1 : kGoalActions);
}

void GoalActions::decide(const planning::PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  if (config_.planner_actions()) {
    // Each action's planner's best goal; every planner reaches the same cells, so none or all have one.
    goals_.clear();
    for (int a = 0; a < kGoalActions; ++a) {
      use_planner(a);
      const std::vector<int> best = rank(input);
      if (best.empty()) break;
      goals_.push_back(best[0]);
    }
    if (goals_.size() != static_cast<std::size_t>(kGoalActions)) goals_.clear();
  } else {
    const auto cells = static_cast<std::size_t>(k.width() * k.height());
    const bool ranked_here = ranked_agent_ == input.agent && ranked_knowledge_.size() == cells &&
                             std::equal(ranked_knowledge_.begin(), ranked_knowledge_.end(), k.values());
    goals_ = ranked_here ? std::move(ranked_goals_) : rank(input);
  }
  ranked_knowledge_.clear();
  paths_.resize(goals_.size());
  field_.compute(k, input.agent);
  for (std::size_t g = 0; g < goals_.size(); ++g) {
    field_.path_from_goal(k, Cell{goals_[g] % k.width(), goals_[g] / k.width()}, paths_[g]);
    std::reverse(paths_[g].begin(), paths_[g].end());
  }
  goal_ = -1;
  following_ = false;
  moves_ = 0;
}

void GoalActions::begin(int action) {
  if (action < 0 || action >= kGoalActions)
    throw std::invalid_argument(fmt::format("goal actions: action {} is outside 0..{}", action, kGoalActions - 1));
  const auto rank = static_cast<std::size_t>(action) < goals_.size() ? static_cast<std::size_t>(action) : 0;
  goal_ = goals_.empty() ? -1 : goals_[rank];
  following_ = rank == 0;  // of the ranks, only the planner's own best goal is followed
  use_planner(action);
  moves_ = 0;
}

std::optional<int> GoalActions::next_move(const planning::PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  if (goal_ < 0 || moves_ >= config_.max_moves) return std::nullopt;
  if (config_.planner_actions()) {
    // The action's planner drives every move of the decision, re-planned on the growing map.
    if (moves_ > 0) {
      const std::vector<int> best = rank(input);
      if (best.empty()) return std::nullopt;  // nothing reachable left to expose
      goal_ = best[0];
    }
  } else {
    if (goal_ == input.agent.y * k.width() + input.agent.x || ranker_.utility(input, goal_) == 0) return std::nullopt;
    if (following_ && moves_ > 0) {
      // The whole ranking, kept with the state it is of: when the planner's best goal has changed, the next
      // decide() is at this very state and reuses it instead of ranking again.
      ranked_goals_ = rank(input);
      if (ranked_goals_.empty() || ranked_goals_[0] != goal_) {
        ranked_agent_ = input.agent;
        ranked_knowledge_.assign(k.values(), k.values() + static_cast<std::ptrdiff_t>(k.width() * k.height()));
        return std::nullopt;
      }
    }
  }
  field_.compute(k, input.agent);
  // Known free cells stay known and free, so a goal that was reachable stays reachable.
  if (field_.distance(goal_) == planning::DistanceField::kUnreachable) return std::nullopt;
  ++moves_;
  return field_.first_action_towards(k, Cell{goal_ % k.width(), goal_ / k.width()});
}

}  // namespace surveyor::rl
