#pragma once
// surveyor-actor: collects rollout chunks with the latest weights the learner published and sends them to
// it over DDS. The rollout itself is rl::RolloutWorker, the same one train_local steps; only where the
// weights come from (the weights topic, transient-local: a late joiner gets the newest at once) and where
// the chunks go (the trajectory topic, back-pressured) differ.
//
// The actor publishes a heartbeat (ActorStatus) every heartbeat_seconds from its loop, and exits by itself
// when the learner has been gone (no live weights writer) for learner_timeout_seconds, so no actor outlives
// its learner for long.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "learner/distributed_config.hpp"

namespace surveyor::actors {

struct ActorOptions {
  learner::RunConfig config;
  std::string run;                          // the DDS partition of the learner to serve
  std::string actor_id;                     // unique within the run
  std::vector<Map> maps;                    // training maps
  std::uint64_t seed = 1;                   // envs and action sampling
  std::int64_t max_chunks = -1;             // stop after this many chunks (tests); -1 = until stopped
  const std::atomic<bool>* stop = nullptr;  // set from a signal handler
};

enum class ActorExit {
  kStopped,      // `stop` was set, or max_chunks reached
  kLearnerGone,  // the learner was gone longer than learner_timeout_seconds
};

struct ActorResult {
  ActorExit exit = ActorExit::kStopped;
  std::uint64_t chunks = 0;
  std::int64_t env_steps = 0;
  std::uint64_t weight_updates = 0;  // weight versions loaded
  std::uint64_t last_version = 0;
};

// Throws on DDS failures and when the learner's weights do not fit this actor's policy (different configs).
[[nodiscard]] ActorResult run_actor(const ActorOptions& options);

// Seed of actor `index` of a run with base seed `seed` (launch gives each actor its own stream).
[[nodiscard]] std::uint64_t actor_seed(std::uint64_t seed, std::uint64_t index);

}  // namespace surveyor::actors
