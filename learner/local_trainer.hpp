#pragma once
// `surveyor train --local`: one process, every component but the transport. A RolloutWorker collects a
// chunk with the current weights, the PpoLearner updates on it, repeat; progress lines, JSON-lines
// metrics and checkpoints as the distributed learner writes them.
#include <cstdint>
#include <filesystem>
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
};

struct LocalTrainResult {
  std::int64_t updates = 0;
  std::int64_t env_steps = 0;
  std::filesystem::path final_checkpoint;
  double wall_seconds = 0.0;
};

LocalTrainResult train_local(const LocalTrainOptions& options);

}  // namespace surveyor::learner
