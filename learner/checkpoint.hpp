#pragma once
// PPO checkpoints: one safetensors file holding the network (its own tensor names), the Adam state
// ("optim.m", "optim.v"), and in `__metadata__` everything needed to use or resume it: the model kind,
// the architecture, the observation settings, the full PPO config, the counters and the RNG states.
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "common/rl/policy.hpp"
#include "learner/adam.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::learner {

struct TrainingCounters {
  std::int64_t updates = 0;
  std::int64_t env_steps = 0;
  std::uint64_t policy_version = 0;
  nn::Rng::State sampling_rng{};   // the rollout worker's action sampling stream
  nn::Rng::State shuffle_rng{};    // the learner's minibatch shuffling stream
  std::uint64_t env_rng = 0;       // the vector env's map / start stream
};

struct PolicyCheckpoint {
  PpoConfig config;
  TrainingCounters counters;
  std::string maps_label;
  nlohmann::json extra;  // evaluation results, notes
};

// Writes atomically. `adam` may be null (an export without optimiser state).
void save_policy_checkpoint(const std::filesystem::path& path, const rl::Policy& policy, const Adam* adam,
                            const PolicyCheckpoint& info);

// Reads the metadata and builds the policy it describes with the stored weights. Throws
// std::runtime_error naming the file and the tensor / field that is missing or malformed.
struct LoadedPolicy {
  std::unique_ptr<rl::Policy> policy;
  PolicyCheckpoint info;
  bool has_optimizer = false;
};
[[nodiscard]] LoadedPolicy load_policy_checkpoint(const std::filesystem::path& path, int threads);
// Restores the Adam state stored in `path` into `adam` (sizes must match).
void load_optimizer_state(const std::filesystem::path& path, Adam& adam);

}  // namespace surveyor::learner
