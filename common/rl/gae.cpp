#include "common/rl/gae.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::rl {

void compute_gae(std::span<const float> rewards, std::span<const float> values, std::span<const float> dones,
                 std::span<const std::uint16_t> moves, std::span<const float> bootstrap_values, int num_steps,
                 int num_envs, const GaeParams& params, std::span<float> advantages, std::span<float> returns) {
  const auto total = static_cast<std::size_t>(num_steps) * static_cast<std::size_t>(num_envs);
  if (rewards.size() != total || values.size() != total || dones.size() != total || advantages.size() != total ||
      returns.size() != total || bootstrap_values.size() != static_cast<std::size_t>(num_envs) ||
      (!moves.empty() && moves.size() != total)) {
    throw std::invalid_argument(fmt::format("compute_gae: spans do not match T={} x N={}", num_steps, num_envs));
  }
  for (std::size_t i = 0; i < moves.size(); ++i) {
    if (moves[i] == 0) throw std::invalid_argument(fmt::format("compute_gae: transition {} took 0 moves", i));
  }
  for (int n = 0; n < num_envs; ++n) {
    float next_value = bootstrap_values[static_cast<std::size_t>(n)];
    float next_advantage = 0.0F;
    for (int t = num_steps - 1; t >= 0; --t) {
      const auto i = static_cast<std::size_t>(t) * static_cast<std::size_t>(num_envs) + static_cast<std::size_t>(n);
      const float not_done = 1.0F - dones[i];
      const float discount =
          moves.empty() || moves[i] == 1 ? params.gamma : std::pow(params.gamma, static_cast<float>(moves[i]));
      const float delta = rewards[i] + discount * next_value * not_done - values[i];
      next_advantage = delta + discount * params.lambda * not_done * next_advantage;
      advantages[i] = next_advantage;
      returns[i] = next_advantage + values[i];
      next_value = values[i];
    }
  }
}

}  // namespace surveyor::rl
