#pragma once
// How much a goal-level policy could gain over the frontier planner, measured with the true map (an
// analysis tool, never a planner): the planner drives an episode from the map's start; at every
// `stride`-th of its moves the episode is replayed to that point, one decision of rank 1..7 is carried out
// (rl::GoalActions: the planner's k-th ranked goal), and the frontier planner finishes the episode. The
// best such single deviation is an upper bound on what one changed decision can save, and the share of
// deviations that beat the planner carrying on from the same point says how rare a good one is.
#include <string>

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

}  // namespace surveyor::rl
