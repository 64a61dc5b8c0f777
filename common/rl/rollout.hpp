#pragma once
// A rollout chunk: what one worker collected with one policy version over T steps of N envs. This is
// the unit that moves from actors to the learner (over DDS in distributed mode, by value in local mode).
#include <cstdint>
#include <string>
#include <vector>

#include "common/rl/vec_env.hpp"

namespace surveyor::rl {

struct RolloutChunk {
  std::string actor_id;                    // who collected it ("local" in one-process training)
  std::uint64_t sequence = 0;              // per-actor chunk counter
  std::uint64_t policy_version = 0;        // weights version used for every action of the chunk
  int num_steps = 0;                       // T
  int num_envs = 0;                        // N
  int observation_size = 0;                // bytes per observation
  std::vector<std::uint8_t> observations;  // [T * N * observation_size], time-major
  std::vector<std::uint8_t> actions;       // [T * N], 0..7
  std::vector<std::uint8_t> hints;         // [T * N] the action prior's move (0..7 or kNoHint); empty without one
  std::vector<float> log_probs;            // [T * N] log pi_old(a | s)
  std::vector<float> values;               // [T * N] V_old(s)
  std::vector<float> rewards;              // [T * N] the env's reward (unscaled)
  std::vector<float> dones;                // [T * N] 1 when the episode ended with this step
  std::vector<std::uint16_t> moves;        // [T * N] moves the step made: 1 each with move actions (VecEnv::moves)
  std::vector<float> bootstrap_values;     // [N] V_old of the observation after the last step
  std::vector<EpisodeStats> episodes;      // episodes that finished inside the chunk

  void resize(int steps, int envs, int obs_size);
  [[nodiscard]] std::size_t transitions() const {
    return static_cast<std::size_t>(num_steps) * static_cast<std::size_t>(num_envs);
  }
};

}  // namespace surveyor::rl
