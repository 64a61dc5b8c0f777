#pragma once
// surveyor-learner: PPO on trajectory chunks that actors publish over DDS. The loop mirrors train_local
// (learner/local_trainer.cpp) with the rollout worker replaced by the wire:
//
//   publish weights v  ->  take chunks (validate, drop those older than max_policy_lag) until the batch holds
//   num_envs * num_steps transitions  ->  PpoLearner::update  ->  v + 1, publish, metrics, status, checkpoint
//
// It never waits on any particular actor: actors join and leave at any time (heartbeats + DDS liveliness say
// how many are alive). Checkpoints are periodic, on stop (SIGTERM) and at the end, written atomically, the
// last keep_checkpoints kept; resuming continues the update, env-step and version counters, the optimiser
// and the shuffling stream exactly, and republishes the checkpoint's weights, which the actors then use.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "learner/distributed_config.hpp"

namespace surveyor::learner {

struct DistributedLearnerOptions {
  RunConfig config;
  std::string run;                                // the DDS partition: only actors of this run are heard
  std::filesystem::path run_dir;                  // metrics.jsonl, distributed.jsonl, checkpoints/
  std::filesystem::path resume_from;              // a checkpoint to continue from (empty: start fresh)
  std::filesystem::path init_from;                // a fresh start from this policy's weights (policy_start.hpp)
  std::vector<Map> maps;                          // training maps, for the imitation warm start (bc_steps > 0)
  std::string maps_label = "distributed actors";  // stored in checkpoints
  std::int64_t stop_after_updates = -1;           // stop (with a checkpoint) after this many updates; -1 = the budget
  const std::atomic<bool>* stop = nullptr;        // set from a signal handler: checkpoint and return
};

struct DistributedLearnerResult {
  std::int64_t updates = 0;
  std::int64_t env_steps = 0;
  std::filesystem::path final_checkpoint;
  bool stopped = false;  // by `stop` rather than the budget
};

[[nodiscard]] DistributedLearnerResult run_distributed_learner(const DistributedLearnerOptions& options);

// The checkpoint with the highest update number in `dir` ("update_NNNNNNN.safetensors"); empty if none.
[[nodiscard]] std::filesystem::path latest_checkpoint(const std::filesystem::path& dir);

}  // namespace surveyor::learner
