#pragma once
// ============================================================================================
//  MappingEnv: the grid-world mapping task of the paper, and Surveyor's tutorial file.
// ============================================================================================
//
// Read this file first: every learner, planner and evaluation in Surveyor drives this class.
//
// The task. A building is a 2D occupancy grid (free / obstacle) whose outer boundary is known. An agent
// stands on a free cell and must expose as much of the building as it is asked to (the target exposure,
// 85% or 98% in the paper) in as few steps as possible.
//
// One episode:
//
//     MappingEnv env(EnvConfig{});          // sensor, reward and episode settings
//     StepResult r = env.reset(map);       // agent at map.start, first sensor sweep already done
//     while (!r.done) {
//       int action = planner.act(env);     // 0..7, see common/grid/moves.hpp
//       r = env.step(action);
//     }
//     bool mapped = r.success;             // target exposure reached within max_steps
//
// Per step:
//  1. The agent tries to move to one of its 8 neighbours. A move into an obstacle, off the grid, or a
//     diagonal between two cells of which one is an obstacle (no corner cutting) is NOT executed: the agent
//     stays and the step counts as a collision. Collisions still cost a step.
//  2. After a move the 16 range sensors fire from the new cell (see sensor.hpp for the exact ray model);
//     every crossed cell is revealed in the knowledge map with its true value.
//  3. Reward (the paper's eq. "non-stationary reward"):
//         r = -1 + ( -l                      if the move collided
//                   d * n_new * (E^4 + w)    otherwise )
//     with n_new the building cells exposed by this step, E the exposure after it, l and d from EnvConfig.
//     w = 0 is the paper's reward. w > 0 (exposure_reward_linear) adds a reward linear in the newly exposed
//     cells: with E^4 alone a random policy (E ~ 0.2 after 400 steps on d1) earns almost nothing for
//     exploring, and PPO on 2 cores spends its budget learning only to avoid walls (docs/RESULTS.md).
//     With exposure_reward_integral the exposure term is d * N * (F(min(E, T)) - F(min(E_prev, T))), the
//     integral of the same density (E^4 + w) over the exposure this step gained up to the target T
//     (F(E) = E^5 / 5 + w E, N the building cells). It is a potential: an episode's exposure rewards sum
//     to d * N * (F(T) - F(E_0)) on every successful path, so with gamma 1 the return is a constant minus
//     the steps and the collision penalties, the task's own objective. The per-cell sum pays for exposing
//     cells in large chunks late (E after the step) and for the cells past the target on the last step,
//     which on d1 is worth as much as ten steps (docs/RESULTS.md, "The reward PPO maximises"). On the
//     exposure with prediction (rl::VecEnv), which falls when a prediction withdraws cells, a fall earns
//     nothing, so there the sum is exact only while the decided cells only grow.
//  4. The episode ends (done) when E >= target_exposure (success) or after max_steps steps.
//
// Determinism: the environment has no randomness of its own. The same map, start and actions give the
// same states, rewards and exposures bit for bit; randomness (which map, which start) belongs to the
// caller's seeded RNG.
//
// What the agent sees is in observation.hpp (the agent-centred image of the knowledge map).
#include <vector>

#include "common/grid/map.hpp"
#include "common/sim/knowledge.hpp"
#include "common/sim/sensor.hpp"

namespace surveyor::sim {

struct EnvConfig {
  SensorConfig sensor;                    // 16 rays, range 20 cells
  int max_steps = 400;                    // episode length limit (the paper's success criterion)
  double target_exposure = 0.98;          // E at which the episode succeeds, in (0, 1]
  float collision_penalty = 2.0F;         // l: extra penalty of a collision (paper: l > 1)
  float exposure_reward_scale = 0.1F;     // d: reward per newly exposed cell at full exposure (E = 1)
  float exposure_reward_linear = 0.0F;    // w: added to E^4 (0 = the paper's reward)
  bool exposure_reward_integral = false;  // the exposure term as the potential of step 3 (false = the paper's)
};

// Throws std::invalid_argument naming the field when a value is out of range.
void validate_env_config(const EnvConfig& config);

struct StepResult {
  float reward = 0.0F;    // the paper's reward of this step (0 after reset)
  int newly_exposed = 0;  // n_new: building cells first exposed by this step
  bool collided = false;  // the move was refused
  bool done = false;      // success or step limit
  bool success = false;   // exposure reached the target
};

// The reward of one step (step 3 above): a collision, or a move that exposed `newly_exposed` of the map's
// `building_cells` and left the exposure at `exposure`. (The +pred training envs, rl::VecEnv, score it on the
// exposure with prediction.)
[[nodiscard]] float step_reward(const EnvConfig& config, bool collided, int newly_exposed, double exposure,
                                int building_cells);

class MappingEnv {
 public:
  explicit MappingEnv(const EnvConfig& config);

  // Starts an episode on `map` (which must outlive the episode) at `map.start`, and senses once. The
  // returned result has reward 0 and newly_exposed = cells exposed by that first sweep.
  StepResult reset(const Map& map);
  // Same, from another start cell (must be free); throws std::invalid_argument otherwise.
  StepResult reset(const Map& map, Cell start);

  // Applies one action (0..7); throws std::logic_error after the episode is done and
  // std::invalid_argument for an action outside 0..7.
  StepResult step(int action);

  [[nodiscard]] const EnvConfig& config() const { return config_; }
  [[nodiscard]] const RayTable& rays() const { return rays_; }
  [[nodiscard]] const Map& truth() const { return *map_; }
  [[nodiscard]] const KnowledgeMap& knowledge() const { return knowledge_; }
  [[nodiscard]] Cell agent() const { return agent_; }
  [[nodiscard]] int steps() const { return steps_; }
  [[nodiscard]] double exposure() const { return knowledge_.exposure(); }
  [[nodiscard]] bool done() const { return done_; }
  // Whether the agent could execute `action` now, judged on the true map (what a collision check
  // on the robot would say). Planners must use the knowledge map instead.
  [[nodiscard]] bool move_is_valid(int action) const;

 private:
  int sense();  // casts all rays from the agent, returns newly exposed building cells

  EnvConfig config_;
  RayTable rays_;
  const Map* map_ = nullptr;
  KnowledgeMap knowledge_;
  Cell agent_;
  int steps_ = 0;
  bool done_ = true;
};

}  // namespace surveyor::sim
