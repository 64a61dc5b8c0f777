#pragma once
// N mapping environments stepped together, as PPO consumes them: one batched observation buffer, and
// automatic reset to a new map when an episode ends.
//
// Randomness: map choice and (optionally) the start cell come from one seeded splitmix64 stream per
// VecEnv, so a VecEnv with the same seed, maps and actions reproduces bit for bit.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "common/grid/map.hpp"
#include "common/nn/thread_pool.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/planning/planner.hpp"
#include "common/predict/synthesized_view.hpp"
#include "common/rl/goal_actions.hpp"
#include "common/sim/mapping_env.hpp"
#include "common/sim/observation.hpp"

namespace surveyor::rl {

// A curriculum for the end of an episode, where a policy spends few of its training steps but fails most:
// with probability `fraction` an episode begins where a teacher, run from the map's start cell, first
// reached an exposure drawn uniformly from [min_exposure, max_exposure] (never at or past the target: the
// prefix stops one step before an end). The teacher's moves are part of the episode (its step count, the
// step limit, snapshots), not of the policy's rollout; such episodes are left out of the episode stats, so
// success rates stay those of whole episodes. The teacher's moves are computed once per map and cached.
struct EndgameStarts {
  double fraction = 0.0;  // 0 = off: no extra random draws, so every other setting behaves as before
  double min_exposure = 0.8;
  double max_exposure = 0.95;
  // The teacher's moves (0..7) from map.start until its episode ends; must not collide. Required if fraction > 0.
  std::function<std::vector<std::uint8_t>(const Map&)> teacher;
};

inline constexpr std::uint8_t kNoHint = 255;  // no hint: the planner has no move (rl::Policy adds no prior)

// Makes the planner whose move is each observation's hint (rl::Policy's action prior): one per env, reset
// at every episode start and asked at every state of the episode, in order, so a planner with memory (the
// frontier planner's tie-break to its previous goal) sees what it would see driving the episode itself.
using HintPlannerFactory = std::function<std::unique_ptr<planning::Planner>()>;

struct VecEnvConfig {
  sim::EnvConfig env;                  // task: sensor, reward, target, step limit
  sim::ObservationConfig observation;  // state image
  int num_envs = 16;                   // environments in this vector
  std::uint64_t seed = 1;              // map and start choice
  bool random_start = true;            // start each episode on a random free cell instead of map.start
  EndgameStarts endgame;               // off by default
  HintPlannerFactory hint_planner;     // empty = no hints
  int threads = 1;                     // threads stepping the envs (results do not depend on it)
  // The goal action space (common/rl/goal_actions.hpp): actions are the frontier planner's 8 ranked goals,
  // one step() carries each env's decision out (several moves, rewards summed), the observation needs
  // observation.goal_channels = 8, and the hint of every observation is action 0 (the planner's own goal),
  // so the action prior works as with moves; no hint_planner then.
  GoalActionConfig goal_actions;
  // Prediction in the loop (ppo+pred, the paper's model-based mode; needs goal actions, no end-game
  // starts): makes each env's predict::SynthesizedView. The image, the ranked goals and the moves are then
  // those of its planning map (the synthesised map, the agent's neighbours as observed), exactly as
  // predict::PredictedPlanner gives them to a policy in `surveyor eval --planner ppo+pred`. The episode's
  // exposure is the exposure with prediction (common/planning/episode.hpp): the target, the reward's n_new
  // (building cells newly decided) and E, and EpisodeStats::final_exposure are taken on it. When no goal is
  // left on the synthesised map (a false wall closed the way), the cost-utility planner on the observed map
  // makes the move (a fresh one each time, so a replay reproduces it). Empty = off.
  std::function<std::unique_ptr<predict::SynthesizedView>()> prediction;
  // With `prediction`: use it as frontier+prior does (predict::PriorGainPlanner) instead. The image, the
  // moves and the exposure are the observed ones; only the goals' ranking sees the prediction, its rays
  // stopped by the unknown cells predicted to be obstacles (planning::PlannerInput::view_blockers).
  bool prediction_as_prior = false;
};

// What happened in one finished episode.
struct EpisodeStats {
  float episode_return = 0.0F;
  int length = 0;
  float final_exposure = 0.0F;
  bool success = false;
};

// One env's episode so far, enough to replay it (VecEnv::snapshot).
struct EnvSnapshot {
  int map_index = 0;                  // into the VecEnv's maps
  int start_cell = 0;                 // y * width + x
  std::vector<std::uint8_t> actions;  // moves since the episode began, 0..7 (an end-game start's teacher moves first)
  bool endgame = false;               // began as an end-game start (EndgameStarts): no stats when it ends
};

struct VecEnvSnapshot {
  std::uint64_t rng_state = 0;  // the map / start stream
  std::vector<EnvSnapshot> envs;
};

class VecEnv {
 public:
  // `maps` must outlive the VecEnv and be non-empty; throws std::invalid_argument otherwise.
  VecEnv(const VecEnvConfig& config, const std::vector<Map>& maps);

  [[nodiscard]] int num_envs() const { return config_.num_envs; }
  [[nodiscard]] int observation_size() const { return config_.observation.bytes(); }
  // [num_envs * observation_size] current observations, env-major.
  [[nodiscard]] std::span<const std::uint8_t> observations() const { return observations_; }
  // [num_envs] the hint planner's move (0..7, or kNoHint when it has none) for each current observation;
  // empty without a hint planner.
  [[nodiscard]] std::span<const std::uint8_t> hints() const { return hints_; }
  // [num_envs] the moves each env made in the last step(): 1 with move actions, a goal decision's moves
  // with goal actions (what the learner discounts a transition by: gamma per move).
  [[nodiscard]] std::span<const std::uint16_t> moves() const { return moves_; }
  [[nodiscard]] const sim::MappingEnv& env(int i) const { return *envs_[static_cast<std::size_t>(i)]; }

  // Steps every env with its action; writes rewards and done flags ([num_envs] each). Finished envs are
  // reset at once (their observation is the new episode's first one) and their stats appended to
  // `finished`. With goal actions, one step is one decision per env: the moves to its goal, their rewards
  // summed (EpisodeStats::length still counts moves).
  void step(std::span<const int> actions, std::span<float> rewards, std::span<float> dones,
            std::vector<EpisodeStats>& finished);

  // Everything a checkpoint needs to continue exactly where this VecEnv is: the RNG state and, per env,
  // its map, start cell and the actions taken since the episode began. The simulator is deterministic,
  // so replaying those actions rebuilds every env's mid-episode state bit for bit; that costs at most
  // one step limit of replay per env and keeps checkpoints to a few kilobytes.
  [[nodiscard]] VecEnvSnapshot snapshot() const;
  // Restores a snapshot taken from a VecEnv with the same config and maps. Throws std::invalid_argument
  // naming the env and field that does not fit (env count, map index, start cell, action, an episode
  // that would already have ended).
  void restore(const VecEnvSnapshot& snapshot);

 private:
  void begin_episode(int i);
  void begin_endgame_episode(int i);
  const std::vector<std::uint8_t>& teacher_moves(std::size_t map_index);
  double next_unit();
  void start_episode(int i, std::size_t map_index, int start_cell);
  // The observation (and with goal actions, the decision's goals and hint) of env i's current state.
  void encode(int i, int worker = 0);
  // Carries out env i's goal action; returns the decision's summed result.
  sim::StepResult step_goal(std::size_t i, int action);
  void hint(int i);
  std::uint64_t next_random();
  // The prediction makes the synthesised map env i plans on and is judged on (not prediction_as_prior).
  [[nodiscard]] bool map_prediction() const { return !views_.empty() && !config_.prediction_as_prior; }
  // The knowledge env i plans on and is shown: its observation, or with map prediction the planning map.
  const sim::KnowledgeMap& planning_knowledge(std::size_t i);
  // What env i's goals are ranked and walked on: the planning knowledge, and with prediction_as_prior the
  // predicted obstacles as view blockers.
  planning::PlannerInput goal_input(std::size_t i);
  // With map prediction: `r` (a step of env i) rescored on the exposure with prediction; unchanged without.
  sim::StepResult with_prediction(std::size_t i, sim::StepResult r);
  // The episode of env i has ended (the simulator's end, or the target met with prediction).
  [[nodiscard]] bool ended(std::size_t i) const;

  VecEnvConfig config_;
  const std::vector<Map>* maps_;
  std::vector<std::unique_ptr<sim::MappingEnv>> envs_;
  std::vector<float> returns_;
  std::vector<EnvSnapshot> episodes_;  // per env: map, start and actions of the running episode
  std::vector<std::uint8_t> observations_;
  std::vector<std::vector<std::uint8_t>> scratch_;  // per stepping thread
  std::vector<std::unique_ptr<planning::Planner>> hinters_;
  std::vector<std::unique_ptr<GoalActions>> goals_;               // per env, with goal actions
  std::vector<std::unique_ptr<predict::SynthesizedView>> views_;  // per env, with prediction
  std::vector<int> decided_;       // per env, with map prediction: decided building cells of the synthesised map
  std::vector<double> exposures_;  // per env, with map prediction: the exposure with prediction
  std::vector<char> predicted_;    // per env, with map prediction: the exposure with prediction met the target
  std::vector<std::uint8_t> hints_;
  std::unique_ptr<nn::ThreadPool> pool_;
  std::vector<sim::StepResult> results_;
  std::vector<std::uint16_t> moves_;
  std::vector<std::vector<int>> free_cells_;                             // per map, for random starts
  std::vector<std::optional<std::vector<std::uint8_t>>> teacher_moves_;  // per map, end-game starts' cache
  std::uint64_t rng_state_;
};

}  // namespace surveyor::rl
