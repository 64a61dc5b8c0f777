#include "common/rl/vec_env.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::rl {

VecEnv::VecEnv(const VecEnvConfig& config, const std::vector<Map>& maps)
    : config_(config), maps_(&maps), rng_state_(config.seed) {
  if (maps.empty()) throw std::invalid_argument("VecEnv: no maps to train on");
  if (config.num_envs < 1) throw std::invalid_argument(fmt::format("VecEnv: num_envs = {} must be >= 1", config.num_envs));
  sim::validate_env_config(config.env);
  sim::validate_observation_config(config.observation);
  const auto n = static_cast<std::size_t>(config.num_envs);
  for (std::size_t i = 0; i < n; ++i) envs_.push_back(std::make_unique<sim::MappingEnv>(config.env));
  returns_.assign(n, 0.0F);
  observations_.assign(n * static_cast<std::size_t>(observation_size()), 0);
  scratch_.assign(static_cast<std::size_t>(config.observation.window * config.observation.window), 0);
  if (config.random_start) {
    free_cells_.resize(maps.size());
    for (std::size_t m = 0; m < maps.size(); ++m) {
      for (int i = 0; i < maps[m].cell_count(); ++i) {
        if (maps[m].obstacle[static_cast<std::size_t>(i)] == 0) free_cells_[m].push_back(i);
      }
    }
  }
  for (int i = 0; i < config.num_envs; ++i) begin_episode(i);
}

std::uint64_t VecEnv::next_random() {
  // splitmix64: tiny, fast, and the same on every platform and standard library.
  std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void VecEnv::reseed(std::uint64_t rng_state) {
  rng_state_ = rng_state;
  for (int i = 0; i < config_.num_envs; ++i) begin_episode(i);
}

void VecEnv::begin_episode(int i) {
  const std::size_t m = next_random() % maps_->size();
  const Map& map = (*maps_)[m];
  sim::MappingEnv& env = *envs_[static_cast<std::size_t>(i)];
  if (config_.random_start) {
    const auto& cells = free_cells_[m];
    const int c = cells[next_random() % cells.size()];
    env.reset(map, Cell{c % map.width, c / map.width});
  } else {
    env.reset(map);
  }
  // A start that already meets the target (tiny map) would be a zero-length episode: draw again.
  if (env.done()) {
    begin_episode(i);
    return;
  }
  returns_[static_cast<std::size_t>(i)] = 0.0F;
  encode(i);
}

void VecEnv::encode(int i) {
  const auto size = static_cast<std::size_t>(observation_size());
  const sim::MappingEnv& env = *envs_[static_cast<std::size_t>(i)];
  sim::encode_observation(env.knowledge(), env.agent(), config_.observation,
                          std::span(observations_).subspan(static_cast<std::size_t>(i) * size, size), scratch_);
}

void VecEnv::step(std::span<const int> actions, std::span<float> rewards, std::span<float> dones,
                  std::vector<EpisodeStats>& finished) {
  const auto n = static_cast<std::size_t>(config_.num_envs);
  if (actions.size() != n || rewards.size() != n || dones.size() != n) {
    throw std::invalid_argument(fmt::format("VecEnv::step: spans must hold num_envs = {} entries", n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    sim::MappingEnv& env = *envs_[i];
    const sim::StepResult r = env.step(actions[i]);
    rewards[i] = r.reward;
    dones[i] = r.done ? 1.0F : 0.0F;
    returns_[i] += r.reward;
    if (r.done) {
      finished.push_back(EpisodeStats{returns_[i], env.steps(), static_cast<float>(env.exposure()), r.success});
      begin_episode(static_cast<int>(i));
    } else {
      encode(static_cast<int>(i));
    }
  }
}

}  // namespace surveyor::rl
