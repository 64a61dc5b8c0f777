#pragma once
// Collects rollout chunks: N envs stepped T times with actions sampled from a policy. The same worker
// runs inside `surveyor train --local` and inside every distributed actor; only where the chunk goes and
// where the weights come from differ.
#include <cstdint>
#include <string>
#include <vector>

#include "common/nn/rng.hpp"
#include "common/rl/policy.hpp"
#include "common/rl/rollout.hpp"
#include "common/rl/vec_env.hpp"

namespace surveyor::rl {

class RolloutWorker {
 public:
  // `maps` and `policy` must outlive the worker. `seed` drives both the envs and action sampling.
  RolloutWorker(std::string actor_id, const VecEnvConfig& env_config, const std::vector<Map>& maps, Policy& policy,
                std::uint64_t seed);

  // Steps every env `num_steps` times and fills `chunk` (tagged with `policy_version`).
  void collect(int num_steps, std::uint64_t policy_version, RolloutChunk& chunk);

  [[nodiscard]] std::int64_t env_steps() const { return env_steps_; }
  [[nodiscard]] const VecEnv& envs() const { return envs_; }
  [[nodiscard]] VecEnv& envs() { return envs_; }
  // The action-sampling stream, for checkpoints.
  [[nodiscard]] nn::Rng& rng() { return rng_; }
  void set_env_steps(std::int64_t steps) { env_steps_ = steps; }
  // The next chunk's sequence number (checkpointed so a resumed worker continues the numbering).
  [[nodiscard]] std::uint64_t sequence() const { return sequence_; }
  void set_sequence(std::uint64_t sequence) { sequence_ = sequence; }

 private:
  std::string actor_id_;
  VecEnv envs_;
  Policy* policy_;
  nn::Rng rng_;
  std::uint64_t sequence_ = 0;
  std::int64_t env_steps_ = 0;
  std::vector<int> actions_;
  std::vector<float> log_probs_, values_, rewards_, dones_;
};

}  // namespace surveyor::rl
