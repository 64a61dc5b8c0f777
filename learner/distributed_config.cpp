#include "learner/distributed_config.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "common/util/atomic_file.hpp"

namespace surveyor::learner {

dds::TrajectoryLimits DistributedConfig::trajectory_limits() const {
  return {.max_samples = trajectory_max_samples, .max_samples_per_actor = trajectory_max_per_actor};
}

void add_distributed_fields(ConfigTable& t, DistributedConfig& c) {
  t.add("max_policy_lag", &c.max_policy_lag, "drop chunks older than this many weight versions");
  t.add("actor_envs", &c.actor_envs, "envs per actor (0 = num_envs)");
  t.add("actor_threads", &c.actor_threads, "NN threads per actor");
  t.add("heartbeat_seconds", &c.heartbeat_seconds, "actor heartbeat period");
  t.add("actor_timeout_seconds", &c.actor_timeout_seconds, "learner counts an actor dead after this silence");
  t.add("learner_timeout_seconds", &c.learner_timeout_seconds, "an actor exits after the learner is gone this long");
  t.add("status_seconds", &c.status_seconds, "learner status period while waiting");
  t.add("trajectory_max_samples", &c.trajectory_max_samples, "chunks buffered by the learner's reader");
  t.add("trajectory_max_per_actor", &c.trajectory_max_per_actor, "chunks buffered per actor");
}

void validate(const DistributedConfig& c) {
  auto bad = [](const char* field, const auto& value, const char* rule) {
    throw std::invalid_argument(fmt::format("config field '{}' = {} {}", field, value, rule));
  };
  if (c.max_policy_lag < 0) bad("max_policy_lag", c.max_policy_lag, "must be >= 0");
  if (c.actor_envs < 0) bad("actor_envs", c.actor_envs, "must be >= 0");
  if (c.actor_threads < 1) bad("actor_threads", c.actor_threads, "must be >= 1");
  if (!(c.heartbeat_seconds > 0.0)) bad("heartbeat_seconds", c.heartbeat_seconds, "must be > 0");
  if (!(c.actor_timeout_seconds > c.heartbeat_seconds)) {
    bad("actor_timeout_seconds", c.actor_timeout_seconds, "must exceed heartbeat_seconds");
  }
  if (!(c.learner_timeout_seconds > 0.0)) bad("learner_timeout_seconds", c.learner_timeout_seconds, "must be > 0");
  if (!(c.status_seconds > 0.0)) bad("status_seconds", c.status_seconds, "must be > 0");
  if (c.trajectory_max_per_actor < 1) bad("trajectory_max_per_actor", c.trajectory_max_per_actor, "must be >= 1");
  if (c.trajectory_max_samples < c.trajectory_max_per_actor) {
    bad("trajectory_max_samples", c.trajectory_max_samples, "must be >= trajectory_max_per_actor");
  }
}

RunConfig load_run_config(const std::filesystem::path& config_file, const std::vector<std::string>& overrides) {
  RunConfig c;
  ConfigTable table = ppo_config_table(c.ppo);
  add_distributed_fields(table, c.dist);
  if (!config_file.empty()) table.load_file(config_file);
  for (const std::string& o : overrides) {
    if (o.rfind("--", 0) != 0) throw std::invalid_argument(fmt::format("unexpected argument '{}'", o));
    table.set_assignment(std::string_view(o).substr(2));
  }
  validate(c.ppo);
  validate(c.dist);
  return c;
}

void save_run_config(const std::filesystem::path& path, const RunConfig& config) {
  RunConfig copy = config;
  ConfigTable table = ppo_config_table(copy.ppo);
  add_distributed_fields(table, copy.dist);
  write_file_atomically(path, table.to_json().dump(2) + "\n");
}

std::string describe(const RunConfig& config) {
  RunConfig copy = config;
  ConfigTable table = ppo_config_table(copy.ppo);
  add_distributed_fields(table, copy.dist);
  return table.describe();
}

wire::ChunkLimits chunk_limits(const PpoConfig& config) {
  wire::ChunkLimits limits;
  limits.obs_channels = static_cast<std::uint32_t>(vec_env_config(config, 1, 0).observation.channels());
  limits.obs_height = static_cast<std::uint32_t>(config.obs_output);
  limits.obs_width = static_cast<std::uint32_t>(config.obs_output);
  limits.hints = config.frontier_prior > 0.0F;
  return limits;
}

int actor_envs(const RunConfig& config) {
  return config.dist.actor_envs > 0 ? config.dist.actor_envs : config.ppo.num_envs;
}

int chunks_per_batch(const RunConfig& config) {
  const int envs = actor_envs(config);
  return (config.ppo.num_envs + envs - 1) / envs;
}

dds::TrajectoryLimits trajectory_limits(const RunConfig& config) {
  dds::TrajectoryLimits limits = config.dist.trajectory_limits();
  limits.max_samples_per_actor = std::max(limits.max_samples_per_actor, chunks_per_batch(config) + 1);
  limits.max_samples = std::max(limits.max_samples, limits.max_samples_per_actor);
  return limits;
}

}  // namespace surveyor::learner
