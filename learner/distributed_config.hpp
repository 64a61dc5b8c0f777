#pragma once
// Settings of a distributed run that PpoConfig does not have: policy lag, timeouts, heartbeats, DDS buffer
// limits. They live in the same --config YAML file and the same --key=value overrides as the PPO fields
// (one combined table, load_run_config), so the learner, every actor and `surveyor launch` read one file.
// What the PPO fields mean in distributed mode: num_envs * num_steps is the learner's batch (it trains
// once it has taken at least that many transitions); each actor runs actor_envs envs (0 = num_envs) and
// publishes chunks of num_steps steps.
#include <filesystem>
#include <string>
#include <vector>

#include "common/dds/qos.hpp"
#include "common/util/config_table.hpp"
#include "common/wire/validation.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::learner {

struct DistributedConfig {
  int max_policy_lag = 4;                 // chunks older than this many weight versions are dropped
  int actor_envs = 0;                     // envs per actor (0 = num_envs)
  int actor_threads = 1;                  // NN threads per actor
  double heartbeat_seconds = 0.5;         // actor heartbeat (ActorStatus) period
  double actor_timeout_seconds = 10.0;    // the learner counts an actor dead after this long without a heartbeat
  double learner_timeout_seconds = 30.0;  // an actor exits after the learner is gone this long
  double status_seconds = 1.0;            // learner status period while it waits for chunks
  int trajectory_max_samples = 64;        // chunks buffered in the learner's reader, all actors together
  int trajectory_max_per_actor = 16;      // ... per actor

  [[nodiscard]] dds::TrajectoryLimits trajectory_limits() const;
};

// Adds the distributed fields to `table` (`config` must outlive it).
void add_distributed_fields(ConfigTable& table, DistributedConfig& config);
// Throws std::invalid_argument naming the first field out of range.
void validate(const DistributedConfig& config);

struct RunConfig {
  PpoConfig ppo;
  DistributedConfig dist;
};
// Defaults, then `config_file` (if not empty), then each "--key=value" of `overrides`, then validation.
// Errors name the file or the field.
[[nodiscard]] RunConfig load_run_config(const std::filesystem::path& config_file,
                                        const std::vector<std::string>& overrides);
// Writes every field as JSON (which load_run_config reads back exactly), atomically: how `surveyor launch`
// hands one config to the learner and every actor.
void save_run_config(const std::filesystem::path& path, const RunConfig& config);
// Every field, for the startup log.
[[nodiscard]] std::string describe(const RunConfig& config);

// The shape a chunk of this run must have.
[[nodiscard]] wire::ChunkLimits chunk_limits(const PpoConfig& config);
// Envs per actor.
[[nodiscard]] int actor_envs(const RunConfig& config);
// Chunks of one actor that fill one learner batch: ceil(num_envs / actor_envs). An actor sends at most this
// many chunks with one weights version, then waits for the next (actors/actor.hpp).
[[nodiscard]] int chunks_per_batch(const RunConfig& config);
// The trajectory QoS limits both sides use: trajectory_max_per_actor, raised to chunks_per_batch + 1 so that
// an actor's chunks of one weights version always fit in the learner's reader (a full reader would stall
// Cyclone's receive thread for every topic, see docs/TRANSPORT.md), and trajectory_max_samples at least that.
[[nodiscard]] dds::TrajectoryLimits trajectory_limits(const RunConfig& config);

}  // namespace surveyor::learner
