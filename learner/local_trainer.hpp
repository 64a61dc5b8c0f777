#pragma once
// `surveyor train --local`: one process, every component but the transport. A RolloutWorker collects a
// chunk with the current weights, the PpoLearner updates on it, repeat; progress lines, JSON-lines
// metrics and checkpoints as the distributed learner writes them.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::learner {

struct LocalTrainOptions {
  PpoConfig config;
  std::vector<Map> maps;                 // training maps
  std::string maps_label;                // where they came from (file, kind, seed), stored in checkpoints
  std::filesystem::path run_dir;         // metrics.jsonl, checkpoints/
  std::filesystem::path resume_from;     // a checkpoint to continue from (empty: start fresh)
  std::filesystem::path init_from;       // a fresh run starting from this policy's weights (warm_start_policy)
                                         // instead of the imitation warm start
  std::int64_t stop_after_updates = -1;  // stop early (tests, time-boxed runs); -1 = run the budget
  // Asked before every update and every minibatch (`surveyor train` passes the SIGINT / SIGTERM flag): once
  // true, the run stops within a minibatch, abandons an update it is in (PpoLearner::update) and saves
  // latest.safetensors as of the last whole update, with the rollout that update would have used not yet
  // collected, so `--resume` continues exactly as if the run had not stopped.
  std::function<bool()> stop;
};

struct LocalTrainResult {
  std::int64_t updates = 0;
  std::int64_t env_steps = 0;
  std::filesystem::path final_checkpoint;
  double wall_seconds = 0.0;
  bool stopped = false;  // `stop` ended the run before its budget
};

LocalTrainResult train_local(const LocalTrainOptions& options);

}  // namespace surveyor::learner
