#include "common/rl/goal_actions.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::rl {

void validate_goal_action_config(const GoalActionConfig& config) {
  if (config.max_moves < 0 || config.max_moves > 400)
    throw std::invalid_argument(fmt::format("goal actions: max_moves = {} must be in 0..400", config.max_moves));
}

GoalActions::GoalActions(const GoalActionConfig& config) : config_(config), ranker_(config.ranking) {
  validate_goal_action_config(config);
}

void GoalActions::decide(const planning::PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  const auto cells = static_cast<std::size_t>(k.width() * k.height());
  const bool ranked_here = ranked_agent_ == input.agent && ranked_knowledge_.size() == cells &&
                           std::equal(ranked_knowledge_.begin(), ranked_knowledge_.end(), k.values());
  goals_ = ranked_here ? std::move(ranked_goals_) : ranker_.ranked_goals(input, kGoalActions);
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
  following_ = rank == 0;
  moves_ = 0;
}

std::optional<int> GoalActions::next_move(const planning::PlannerInput& input) {
  const sim::KnowledgeMap& k = input.knowledge;
  if (goal_ < 0 || moves_ >= config_.max_moves || goal_ == input.agent.y * k.width() + input.agent.x)
    return std::nullopt;
  if (ranker_.utility(input, goal_) == 0) return std::nullopt;
  if (following_ && moves_ > 0) {
    // The whole ranking, kept with the state it is of: when the planner's best goal has changed, the next
    // decide() is at this very state and reuses it instead of ranking again.
    ranked_goals_ = ranker_.ranked_goals(input, kGoalActions);
    if (ranked_goals_.empty() || ranked_goals_[0] != goal_) {
      ranked_agent_ = input.agent;
      ranked_knowledge_.assign(k.values(), k.values() + static_cast<std::ptrdiff_t>(k.width() * k.height()));
      return std::nullopt;
    }
  }
  field_.compute(k, input.agent);
  // Known free cells stay known and free, so a goal that was reachable stays reachable.
  if (field_.distance(goal_) == planning::DistanceField::kUnreachable) return std::nullopt;
  ++moves_;
  return field_.first_action_towards(k, Cell{goal_ % k.width(), goal_ / k.width()});
}

}  // namespace surveyor::rl
