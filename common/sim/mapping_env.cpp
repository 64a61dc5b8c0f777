#include "common/sim/mapping_env.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "common/grid/moves.hpp"

namespace surveyor::sim {

void validate_env_config(const EnvConfig& config) {
  auto bad = [](const char* field, auto value, const char* range) {
    throw std::invalid_argument(fmt::format("env config: {} = {} is outside {}", field, value, range));
  };
  if (!(config.target_exposure > 0.0 && config.target_exposure <= 1.0))
    bad("target_exposure", config.target_exposure, "(0, 1]");
  if (config.max_steps < 1 || config.max_steps > 1'000'000) bad("max_steps", config.max_steps, "1..1000000");
  if (!std::isfinite(config.collision_penalty) || config.collision_penalty < 0.0F)
    bad("collision_penalty", config.collision_penalty, "[0, inf)");
  if (!std::isfinite(config.exposure_reward_scale) || config.exposure_reward_scale < 0.0F) {
    bad("exposure_reward_scale", config.exposure_reward_scale, "[0, inf)");
  }
  if (!std::isfinite(config.exposure_reward_linear) || config.exposure_reward_linear < 0.0F) {
    bad("exposure_reward_linear", config.exposure_reward_linear, "[0, inf)");
  }
}

MappingEnv::MappingEnv(const EnvConfig& config) : config_(config), rays_(config.sensor) {
  validate_env_config(config_);
}

StepResult MappingEnv::reset(const Map& map) { return reset(map, map.start); }

StepResult MappingEnv::reset(const Map& map, Cell start) {
  if (!map.in_bounds(start.x, start.y) || map.is_obstacle(start.x, start.y)) {
    throw std::invalid_argument(
        fmt::format("MappingEnv::reset: start ({}, {}) of map '{}' is not a free cell", start.x, start.y, map.name));
  }
  map_ = &map;
  knowledge_ = KnowledgeMap(map);
  agent_ = start;
  steps_ = 0;
  done_ = false;
  // The agent's own cell is free and known; the first sweep maps the surroundings.
  int exposed = knowledge_.reveal(map.index(start.x, start.y), false) ? 1 : 0;
  exposed += sense();
  StepResult result;
  result.newly_exposed = exposed;
  result.success = knowledge_.exposure() >= config_.target_exposure;
  result.done = done_ = result.success;
  return result;
}

int MappingEnv::sense() {
  int exposed = 0;
  const std::uint8_t* truth = map_->obstacle.data();
  cast_rays(
      rays_, agent_.x, agent_.y, map_->width, map_->height, [truth](int i) { return truth[i] != 0; },
      [&](int i) { exposed += knowledge_.reveal(i, truth[i] != 0) ? 1 : 0; });
  return exposed;
}

float step_reward(const EnvConfig& config, bool collided, int newly_exposed, double exposure, int building_cells) {
  if (collided) return -1.0F - config.collision_penalty;
  if (config.exposure_reward_integral) {
    const double w = config.exposure_reward_linear;
    const auto potential = [&](double e) {
      const double x = std::min(e, config.target_exposure);
      const double x2 = x * x;
      return x2 * x2 * x / 5.0 + w * x;
    };
    const double before = exposure - static_cast<double>(newly_exposed) / building_cells;
    return -1.0F + static_cast<float>(static_cast<double>(config.exposure_reward_scale) * building_cells *
                                      (potential(exposure) - potential(before)));
  }
  const double e2 = exposure * exposure;
  return -1.0F + static_cast<float>(config.exposure_reward_scale * static_cast<float>(newly_exposed) *
                                    (e2 * e2 + config.exposure_reward_linear));
}

bool MappingEnv::move_is_valid(int action) const {
  return move_allowed(map_->obstacle.data(), map_->width, map_->height, agent_, action);
}

StepResult MappingEnv::step(int action) {
  if (done_) throw std::logic_error("MappingEnv::step called on a finished episode; call reset first");
  if (action < 0 || action >= kNumMoves) {
    throw std::invalid_argument(fmt::format("MappingEnv::step: action {} is outside 0..7", action));
  }
  StepResult result;
  ++steps_;
  if (move_is_valid(action)) {
    agent_ = move_target(agent_, action);
    result.newly_exposed = sense();
  } else {
    result.collided = true;
  }
  result.reward =
      step_reward(config_, result.collided, result.newly_exposed, knowledge_.exposure(), knowledge_.building_cells());
  result.success = knowledge_.exposure() >= config_.target_exposure;
  result.done = done_ = result.success || steps_ >= config_.max_steps;
  return result;
}

}  // namespace surveyor::sim
