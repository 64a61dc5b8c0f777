#pragma once
// N mapping environments stepped together, as PPO consumes them: one batched observation buffer, and
// automatic reset to a new map when an episode ends.
//
// Randomness: map choice and (optionally) the start cell come from one seeded splitmix64 stream per
// VecEnv, so a VecEnv with the same seed, maps and actions reproduces bit for bit.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "common/grid/map.hpp"
#include "common/sim/mapping_env.hpp"
#include "common/sim/observation.hpp"

namespace surveyor::rl {

struct VecEnvConfig {
  sim::EnvConfig env;                 // task: sensor, reward, target, step limit
  sim::ObservationConfig observation; // state image
  int num_envs = 16;                  // environments in this vector
  std::uint64_t seed = 1;             // map and start choice
  bool random_start = true;           // start each episode on a random free cell instead of map.start
};

// What happened in one finished episode.
struct EpisodeStats {
  float episode_return = 0.0F;
  int length = 0;
  float final_exposure = 0.0F;
  bool success = false;
};

class VecEnv {
 public:
  // `maps` must outlive the VecEnv and be non-empty; throws std::invalid_argument otherwise.
  VecEnv(const VecEnvConfig& config, const std::vector<Map>& maps);

  [[nodiscard]] int num_envs() const { return config_.num_envs; }
  [[nodiscard]] int observation_size() const { return config_.observation.pixels(); }
  // [num_envs * observation_size] current observations, env-major.
  [[nodiscard]] std::span<const std::uint8_t> observations() const { return observations_; }
  [[nodiscard]] const sim::MappingEnv& env(int i) const { return *envs_[static_cast<std::size_t>(i)]; }

  // Steps every env with its action; writes rewards and done flags ([num_envs] each). Finished envs are
  // reset at once (their observation is the new episode's first one) and their stats appended to
  // `finished`.
  void step(std::span<const int> actions, std::span<float> rewards, std::span<float> dones,
            std::vector<EpisodeStats>& finished);

  // The map/start RNG state, stored in checkpoints.
  [[nodiscard]] std::uint64_t rng_state() const { return rng_state_; }
  // Sets the RNG state and starts a fresh episode in every env. (A checkpoint does not hold the envs'
  // mid-episode state; resume therefore equals an uninterrupted run only when checkpoints are taken
  // at points where the uninterrupted run also restarts every env — see learner/ for how that is kept.)
  void reseed(std::uint64_t rng_state);

 private:
  void begin_episode(int i);
  void encode(int i);
  std::uint64_t next_random();

  VecEnvConfig config_;
  const std::vector<Map>* maps_;
  std::vector<std::unique_ptr<sim::MappingEnv>> envs_;
  std::vector<float> returns_;
  std::vector<std::uint8_t> observations_;
  std::vector<std::uint8_t> scratch_;
  std::vector<std::vector<int>> free_cells_;  // per map, for random starts
  std::uint64_t rng_state_;
};

}  // namespace surveyor::rl
