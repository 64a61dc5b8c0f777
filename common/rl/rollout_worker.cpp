#include "common/rl/rollout_worker.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace surveyor::rl {

RolloutWorker::RolloutWorker(std::string actor_id, const VecEnvConfig& env_config, const std::vector<Map>& maps,
                             Policy& policy, std::uint64_t seed)
    : actor_id_(std::move(actor_id)),
      envs_(
          [&] {
            VecEnvConfig c = env_config;
            c.seed = seed;
            return c;
          }(),
          maps),
      policy_(&policy),
      rng_(seed ^ 0xA5A5A5A5DEADBEEFULL) {
  const auto n = static_cast<std::size_t>(envs_.num_envs());
  actions_.resize(n);
  log_probs_.resize(n);
  values_.resize(n);
  rewards_.resize(n);
  dones_.resize(n);
}

void RolloutWorker::collect(int num_steps, std::uint64_t policy_version, RolloutChunk& chunk) {
  const int n = envs_.num_envs();
  const int obs_size = envs_.observation_size();
  chunk.resize(num_steps, n, obs_size);
  chunk.actor_id = actor_id_;
  chunk.sequence = sequence_++;
  chunk.policy_version = policy_version;
  const bool hinted = policy_->uses_hints();
  if (hinted && envs_.hints().empty())
    throw std::invalid_argument("RolloutWorker: the policy takes hints, the envs have no hint planner");
  chunk.hints.assign(hinted ? chunk.transitions() : 0, kNoHint);
  const auto per_step = static_cast<std::size_t>(n);
  for (int t = 0; t < num_steps; ++t) {
    const auto base = static_cast<std::size_t>(t) * per_step;
    const std::span<const std::uint8_t> obs = envs_.observations();
    std::memcpy(chunk.observations.data() + base * static_cast<std::size_t>(obs_size), obs.data(), obs.size());
    const std::span<const std::uint8_t> hints = hinted ? envs_.hints() : std::span<const std::uint8_t>{};
    if (hinted) std::copy(hints.begin(), hints.end(), chunk.hints.begin() + static_cast<std::ptrdiff_t>(base));
    policy_->act(obs, n, rng_, actions_, log_probs_, values_, hints);
    envs_.step(actions_, rewards_, dones_, chunk.episodes);
    for (std::size_t i = 0; i < per_step; ++i) {
      chunk.actions[base + i] = static_cast<std::uint8_t>(actions_[i]);
      chunk.log_probs[base + i] = log_probs_[i];
      chunk.values[base + i] = values_[i];
      chunk.rewards[base + i] = rewards_[i];
      chunk.dones[base + i] = dones_[i];
      chunk.moves[base + i] = envs_.moves()[i];
    }
  }
  policy_->values(envs_.observations(), n, chunk.bootstrap_values);
  env_steps_ += static_cast<std::int64_t>(num_steps) * n;
}

}  // namespace surveyor::rl
