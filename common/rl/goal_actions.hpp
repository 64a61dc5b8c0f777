#pragma once
// The goal action space (optional, PpoConfig::goal_max_moves): the policy's 8 actions are not moves but the
// frontier planner's 8 best goals at this state (common/planning/frontier_planner.hpp, ranked_goals: action
// 0 is the goal the planner itself would head for). The agent then walks a shortest path to the chosen
// goal, re-planned every move on the growing map, until it stands on it, the goal would expose nothing
// more, or `max_moves` moves were made; then the policy decides again. Action 0 also ends as soon as the
// planner's best goal changes (it means "follow the planner"), so a policy that always takes it moves
// exactly as the planner re-planning every move does, while a goal of rank 1-7 is carried out to the end
// (measured: committing to the planner's goal for up to 4-16 moves cost 2-3% more steps on the d1 tuning
// maps, docs/RESULTS.md). An action whose rank has no goal (fewer than 8 candidates) means the best goal.
//
// Why: with moves as actions, PPO on top of the planner (the action prior) has to leave the planner's path
// for several moves in a row to change where the agent goes, and each move back towards the planner's goal
// undoes it; one goal decision covers a whole leg (several moves), so an episode is tens of decisions
// instead of hundreds of moves and a different choice is carried out. The observation shows the goals: one
// image channel per rank with the path to that goal (sim::ObservationConfig::goal_channels).
//
// Planner actions (GoalActionConfig::lambdas, 7 values): action 0 lets the ranking planner drive the next
// max_moves moves, action k the same planner with lambda = lambdas[k - 1] and no end game, re-planning every
// move (a decision ends early only when nothing reachable is left). Always taking action k moves as that
// planner re-planning every move. Why: a rank means a different thing in every state (rank 3 here is
// unrelated to rank 3 there), so a preference that many states share, such as a lower lambda paying off a
// little everywhere, never adds up on one output; "let planner k drive for M moves" means the same
// everywhere, and one decision then carries M moves' worth of its effect instead of the 2-3 of a goal.
// The goal channels show each planner's goal. One FrontierPlanner ranks under all eight lambdas
// (set_cost_weights), sharing its view cache.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "common/planning/frontier_planner.hpp"
#include "common/planning/grid_search.hpp"
#include "common/planning/planner.hpp"

namespace surveyor::rl {

inline constexpr int kGoalActions = 8;  // the policy's 8 outputs: goals of rank 0..7

struct GoalActionConfig {
  int max_moves = 0;  // 0: off (actions are moves); > 0: goal actions, at most this many moves per decision
  planning::FrontierConfig ranking;  // the planner whose goals are ranked (learner: hint_planner_config())
  // Empty: the actions are ranks of the ranking planner's goals. kGoalActions - 1 lambdas: planner actions
  // (action k > 0: the ranking planner with lambdas[k - 1] and no end game drives max_moves moves).
  std::vector<double> lambdas;

  [[nodiscard]] bool enabled() const { return max_moves > 0; }
  [[nodiscard]] bool planner_actions() const { return !lambdas.empty(); }
};

// Goal actions of at most `max_moves` moves per decision with the default planner's ranking.
[[nodiscard]] inline GoalActionConfig goal_action_config(int max_moves) {
  GoalActionConfig c;
  c.max_moves = max_moves;
  return c;
}

// Throws std::invalid_argument for a max_moves outside 0..400, or lambdas that are neither empty nor
// kGoalActions - 1 values >= 0.
void validate_goal_action_config(const GoalActionConfig& config);

// One agent's goal decisions. Not thread-safe; one per environment.
class GoalActions {
 public:
  explicit GoalActions(const GoalActionConfig& config);

  // Forgets the running decision (a new episode).
  void begin_episode() {
    goals_.clear();
    ranked_knowledge_.clear();
    goal_ = -1;
  }
  // Ranks the goals at this state (a decision point): the ranking planner's best 8, or with planner actions
  // each action's planner's best. The ranking depends on the state alone.
  void decide(const planning::PlannerInput& input);
  // False when nothing reachable is left to expose (no goal): then there is nothing to decide.
  [[nodiscard]] bool has_goals() const { return !goals_.empty(); }
  [[nodiscard]] const std::vector<int>& goals() const { return goals_; }
  // Per ranked goal, the shortest path from the agent (excluded) to the goal (last): the goal channels.
  [[nodiscard]] std::span<const std::vector<int>> goal_paths() const { return paths_; }
  // Carries out `action` (0..7; throws std::invalid_argument otherwise) from the last decision.
  void begin(int action);
  // The next move towards the chosen goal, or nullopt once the decision is carried out (on the goal, the
  // goal would expose nothing more, max_moves made) or when there was no goal.
  [[nodiscard]] std::optional<int> next_move(const planning::PlannerInput& input);

 private:
  GoalActionConfig config_;
  planning::FrontierPlanner ranker_;
  // Planner actions: makes ranker_ the planner of `action`.
  void use_planner(int action);
  // The goals ranker_ gives at this state: 8 ranks, or with planner actions its best goal only.
  [[nodiscard]] std::vector<int> rank(const planning::PlannerInput& input);
  planning::DistanceField field_;
  std::vector<int> goals_;
  std::vector<std::vector<int>> paths_;
  // next_move's ranking of the state where following the planner ended (empty knowledge: none).
  std::vector<int> ranked_goals_;
  Cell ranked_agent_{-1, -1};
  std::vector<std::uint8_t> ranked_knowledge_;
  int goal_ = -1;
  bool following_ = false;  // the goal is the planner's best: the decision ends when that changes
  int moves_ = 0;
};

}  // namespace surveyor::rl
