#pragma once
// The learner's gate for trajectory chunks off the wire: validation (shape, lengths, values, size), the
// policy-lag check, and conversion of what passes into an rl::RolloutChunk. Malformed chunks are rejected,
// chunks more than max_policy_lag versions old are dropped, chunks from a version the learner has not
// published are rejected (kFuturePolicy); every outcome is counted and the lag of accepted chunks is kept
// as a histogram, per update and in total. It never throws on bad data. No DDS in here.
#include <cstdint>
#include <string>
#include <vector>

#include "common/rl/rollout.hpp"
#include "common/wire/messages.hpp"
#include "common/wire/validation.hpp"

namespace surveyor::learner {

// Lag (learner version - chunk version) of accepted chunks: counts[lag] for lag 0..max_policy_lag.
struct LagHistogram {
  std::vector<std::uint64_t> counts;
  void add(std::uint64_t lag);
  [[nodiscard]] std::uint64_t total() const;
  [[nodiscard]] double mean() const;        // 0 when empty
  [[nodiscard]] std::uint64_t min() const;  // 0 when empty
  [[nodiscard]] std::uint64_t max() const;  // 0 when empty
  void clear();
};

class ChunkIntake {
 public:
  enum class Outcome { kAccepted, kDropped, kRejected };

  ChunkIntake(const wire::ChunkLimits& limits, std::uint64_t max_policy_lag);

  // Checks `chunk` against the limits and `current_version`; an accepted chunk is written into `out`.
  Outcome offer(const wire::TrajectoryChunk& chunk, std::uint64_t current_version, rl::RolloutChunk& out);
  // Counts a chunk the learner discarded before offering it (its backlog was full): a drop, like a stale one.
  void drop_unoffered() { ++dropped_; }

  [[nodiscard]] std::uint64_t accepted() const { return accepted_; }
  [[nodiscard]] std::uint64_t dropped() const { return dropped_; }
  [[nodiscard]] const wire::RejectCounters& rejects() const { return rejects_; }
  [[nodiscard]] const LagHistogram& total_lag() const { return total_lag_; }
  // Accepted since the last take_update_lag(); returns it and starts a new one.
  [[nodiscard]] LagHistogram take_update_lag();
  [[nodiscard]] const LagHistogram& update_lag() const { return update_lag_; }

 private:
  void log_reject(const wire::TrajectoryChunk& chunk, const wire::ValidationError& error);

  wire::ChunkLimits limits_;
  std::uint64_t max_lag_;
  std::uint64_t accepted_ = 0;
  std::uint64_t dropped_ = 0;
  wire::RejectCounters rejects_;
  LagHistogram total_lag_;
  LagHistogram update_lag_;
};

}  // namespace surveyor::learner
