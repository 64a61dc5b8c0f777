#include "learner/chunk_intake.hpp"

#include <algorithm>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "learner/wire_conversion.hpp"

namespace surveyor::learner {

void LagHistogram::add(std::uint64_t lag) {
  if (counts.size() <= lag) counts.resize(lag + 1, 0);
  ++counts[lag];
}

std::uint64_t LagHistogram::total() const {
  std::uint64_t n = 0;
  for (const auto c : counts) n += c;
  return n;
}

double LagHistogram::mean() const {
  const std::uint64_t n = total();
  if (n == 0) return 0.0;
  double sum = 0.0;
  for (std::size_t lag = 0; lag < counts.size(); ++lag)
    sum += static_cast<double>(lag) * static_cast<double>(counts[lag]);
  return sum / static_cast<double>(n);
}

std::uint64_t LagHistogram::min() const {
  for (std::size_t lag = 0; lag < counts.size(); ++lag) {
    if (counts[lag] > 0) return lag;
  }
  return 0;
}

std::uint64_t LagHistogram::max() const {
  for (std::size_t lag = counts.size(); lag > 0; --lag) {
    if (counts[lag - 1] > 0) return lag - 1;
  }
  return 0;
}

void LagHistogram::clear() { std::fill(counts.begin(), counts.end(), 0); }

ChunkIntake::ChunkIntake(const wire::ChunkLimits& limits, std::uint64_t max_policy_lag)
    : limits_(limits), max_lag_(max_policy_lag) {}

ChunkIntake::Outcome ChunkIntake::offer(const wire::TrajectoryChunk& chunk, std::uint64_t current_version,
                                        rl::RolloutChunk& out) {
  if (auto bad = wire::validate_chunk(chunk, limits_)) {
    rejects_.add(bad->reason);
    log_reject(chunk, *bad);
    return Outcome::kRejected;
  }
  if (auto lag = wire::check_policy_version(chunk.policy_version, current_version, max_lag_)) {
    if (lag->reason == wire::RejectReason::kStalePolicy) {
      ++dropped_;
      spdlog::debug("dropped chunk {} of '{}': {}", chunk.chunk_seq, chunk.actor_id, lag->detail);
      return Outcome::kDropped;
    }
    rejects_.add(lag->reason);
    log_reject(chunk, *lag);
    return Outcome::kRejected;
  }
  try {
    from_wire(chunk, out);
  } catch (const std::invalid_argument& e) {  // validated lengths make this unreachable; count it all the same
    rejects_.add(wire::RejectReason::kBadEncoding);
    log_reject(chunk, {wire::RejectReason::kBadEncoding, e.what()});
    return Outcome::kRejected;
  }
  ++accepted_;
  const std::uint64_t lag = current_version - chunk.policy_version;
  total_lag_.add(lag);
  update_lag_.add(lag);
  return Outcome::kAccepted;
}

LagHistogram ChunkIntake::take_update_lag() {
  LagHistogram out = update_lag_;
  update_lag_.clear();
  return out;
}

void ChunkIntake::log_reject(const wire::TrajectoryChunk& chunk, const wire::ValidationError& error) {
  // Every rejection is counted; the first 20 are logged one by one, then every 100th with the totals.
  const std::uint64_t n = rejects_.total();
  if (n <= 20 || n % 100 == 0) {
    spdlog::warn("rejected chunk {} of '{}': {} ({}); rejected so far: {}", chunk.chunk_seq, chunk.actor_id,
                 wire::to_string(error.reason), error.detail, rejects_.summary());
  }
}

}  // namespace surveyor::learner
