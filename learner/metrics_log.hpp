#pragma once
// Training metrics: a rolling window over finished episodes, and the JSON-lines file with CleanRL's
// metric names (one record per update), which `surveyor report` and the plots read.
#include <cstdint>
#include <deque>
#include <filesystem>
#include <fstream>

#include "common/rl/vec_env.hpp"
#include "learner/ppo_learner.hpp"

namespace surveyor::learner {

class EpisodeWindow {
 public:
  explicit EpisodeWindow(std::size_t capacity) : capacity_(capacity) {}
  void add(const rl::EpisodeStats& e);
  [[nodiscard]] std::int64_t total() const { return total_; }
  [[nodiscard]] double mean_return() const;
  [[nodiscard]] double success_rate() const;
  [[nodiscard]] double mean_length() const;
  [[nodiscard]] double mean_success_length() const;  // NaN when no episode in the window succeeded
  [[nodiscard]] double mean_final_exposure() const;
  [[nodiscard]] bool empty() const { return episodes_.empty(); }

 private:
  std::size_t capacity_;
  std::deque<rl::EpisodeStats> episodes_;
  std::int64_t total_ = 0;
};

class MetricsLog {
 public:
  // Appends to `path` (so a resumed run continues the same file); throws naming the path on failure.
  explicit MetricsLog(const std::filesystem::path& path);
  void write(std::int64_t update, std::int64_t env_steps, const UpdateMetrics& m, const EpisodeWindow& window,
             double sps);

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace surveyor::learner
