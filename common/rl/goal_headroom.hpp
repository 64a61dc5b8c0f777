#pragma once
// How much a goal-level policy could gain over the frontier planner, measured with the true map (an
// analysis tool, never a planner): the planner drives an episode from the map's start; at every
// `stride`-th of its moves the episode is replayed to that point, one decision of rank 1..7 is carried out
// (rl::GoalActions: the planner's k-th ranked goal), and the frontier planner finishes the episode. The
// best such single deviation is an upper bound on what one changed decision can save, and the share of
// deviations that beat the planner carrying on from the same point says how rare a good one is.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/rl/goal_actions.hpp"
#include "common/sim/mapping_env.hpp"

namespace surveyor::rl {

struct HeadroomConfig {
  sim::EnvConfig env;                               // target and step limit
  int stride = 20;                                  // planner moves between decision points (>= 1)
  GoalActionConfig goals = goal_action_config(16);  // how a deviation is carried out (max_moves >= 1)
};

struct HeadroomRecord {
  std::string map_id;
  int planner_steps = 0;  // the frontier planner alone
  bool planner_success = false;
  int best_steps = 0;  // the best single deviation: steps, success, at which planner move, which rank
  bool best_success = false;
  int best_move = -1;  // -1: no deviation beat the planner
  int best_rank = 0;
  int deviations = 0;         // (point, rank) pairs tried
  int better_deviations = 0;  // ... that finished in fewer steps than the planner carrying on from that point
};

// Throws std::invalid_argument for a stride < 1 or goals.max_moves < 1.
void validate_headroom_config(const HeadroomConfig& config);
[[nodiscard]] HeadroomRecord goal_headroom(const Map& map, const HeadroomConfig& config);

// Teacher labels for cloning the rollout-improved planner (one step of policy iteration on the frontier
// planner): states where a goal decision is due, under the policy that always follows the planner (goal
// action 0, so the states are the planner's own), each with the outcome of every rank 0..7 carried out
// and the frontier planner finishing the episode. Like goal_headroom it simulates with the true map, so
// the outcomes are Monte Carlo action values of the planner: training data, never a planner's input.
struct GoalOutcome {
  int steps = 0;  // the episode's steps, from its start
  bool success = false;
  float final_exposure = 0.0F;
};

struct GoalLabel {
  int start_cell = 0;                              // y * width + x of the episode's start
  std::vector<std::uint8_t> moves;                 // from the start to the decision state, 0..7
  std::array<GoalOutcome, kGoalActions> outcomes;  // per rank (rank 0: the planner carrying on)
};

struct GoalLabelConfig {
  sim::EnvConfig env;                               // target and step limit
  int decision_stride = 4;                          // label every this-many-th decision (>= 1)
  GoalActionConfig goals = goal_action_config(16);  // how a decision is carried out (max_moves >= 1)
};

// Throws std::invalid_argument for a decision_stride < 1 or goals.max_moves < 1.
void validate_goal_label_config(const GoalLabelConfig& config);
// The labelled states of one episode on `map` from `start` (a free cell): decisions phase,
// phase + decision_stride, ... of the always-follow-the-planner episode (0 <= phase < decision_stride).
[[nodiscard]] std::vector<GoalLabel> goal_labels(const Map& map, Cell start, const GoalLabelConfig& config, int phase);

}  // namespace surveyor::rl
