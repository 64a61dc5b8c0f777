#pragma once
// PPO checkpoints: the actor-critic and its Adam state in one safetensors file (common/models/model_io.hpp),
// with metadata that makes it self-contained for use and for resuming:
//   "ppo.config"    the full PPO config as JSON (observation settings included, so eval needs no flag; the
//                   frontier planner it was trained around too: one without planner_tour_weight is read as 0)
//   "ppo.counters"  updates, env steps, policy version, the RNG streams (sampling, shuffling, envs) and the
//                   running episodes (map, start, actions so far: replayed on resume, so resuming continues
//                   exactly as the uninterrupted run would)
//   "ppo.maps"      what the policy was trained on;  "ppo.extra"  evaluation results, notes (JSON)
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "common/nn/optim/adam.hpp"
#include "common/rl/policy.hpp"
#include "common/rl/vec_env.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::learner {

struct TrainingCounters {
  std::int64_t updates = 0;
  std::int64_t env_steps = 0;            // PPO's own env steps
  std::int64_t demonstration_steps = 0;  // env steps driven by the frontier planner for the warm start
  std::uint64_t policy_version = 0;
  nn::Rng::State sampling_rng{};     // the rollout worker's action sampling stream
  nn::Rng::State shuffle_rng{};      // the learner's minibatch shuffling stream
  std::uint64_t chunk_sequence = 0;  // the rollout worker's next chunk number
  rl::VecEnvSnapshot envs;           // the vector env's map / start stream and every running episode
};

struct PolicyCheckpoint {
  PpoConfig config;
  TrainingCounters counters;
  std::string maps_label;
  nlohmann::json extra;  // evaluation results, notes
};

// The fresh policy a PPO config describes: the actor-critic for its observation, initialised from its seed.
[[nodiscard]] std::unique_ptr<rl::Policy> make_policy(const PpoConfig& config, int threads);

// Writes atomically. `adam` may be null (an export without optimiser state).
void save_policy_checkpoint(const std::filesystem::path& path, const rl::Policy& policy, const nn::Adam* adam,
                            const PolicyCheckpoint& info);

struct LoadedPolicy {
  std::unique_ptr<rl::Policy> policy;
  std::unique_ptr<nn::Adam> optimizer;  // null if the file has no optimiser state
  PolicyCheckpoint info;
};
// Rebuilds the policy the file describes with its weights (and Adam state). Throws std::runtime_error
// naming the file and the tensor / field that is missing or malformed.
[[nodiscard]] LoadedPolicy load_policy_checkpoint(const std::filesystem::path& path, int threads);

// Starts `target` from the weights of another policy (a fresh run: the caller's counters and optimiser stay
// new). Tensors are matched by name. A convolution weight ([k][k][in][out]) whose source has fewer input
// channels is copied into the first channels and the others are zeroed, so a policy trained on the
// one-channel image computes exactly the same outputs on the two-channel one (obs_global_window) and
// training then learns what the new channel adds. Throws std::runtime_error naming the tensor that is
// missing or has an incompatible shape.
void warm_start_policy(rl::Policy& target, const rl::Policy& source);

}  // namespace surveyor::learner
