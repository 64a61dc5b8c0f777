#include "common/rl/rollout.hpp"

namespace surveyor::rl {

void RolloutChunk::resize(int steps, int envs, int obs_size) {
  num_steps = steps;
  num_envs = envs;
  observation_size = obs_size;
  const std::size_t n = transitions();
  observations.resize(n * static_cast<std::size_t>(obs_size));
  actions.resize(n);
  log_probs.resize(n);
  values.resize(n);
  rewards.resize(n);
  dones.resize(n);
  moves.assign(n, 1);
  bootstrap_values.resize(static_cast<std::size_t>(envs));
  episodes.clear();
}

}  // namespace surveyor::rl
