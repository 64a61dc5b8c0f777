#pragma once
// Checks on samples received from other processes. A malformed sample never reaches the learner's
// buffers: the validators return a structured error that the caller counts (RejectCounters) and logs.
// They never throw on bad data.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "common/wire/messages.hpp"

namespace surveyor::wire {

enum class RejectReason : std::uint8_t {
  kBadId,         // empty or overlong actor/client id
  kBadShape,      // zero or unexpected dimensions
  kOversized,     // over the configured limits
  kBadEncoding,   // unknown observation encoding
  kWrongLength,   // an array's length does not match the declared shape
  kBadAction,     // action index >= kNumActions
  kBadValue,      // out of range (done flag not 0/1, log-prob > 0, exposure outside [0, 1], ...)
  kNonFinite,     // NaN or infinity
  kBadChecksum,   // PolicyWeights checksum mismatch
  kFuturePolicy,  // a policy version the learner has not published yet
  kStalePolicy,   // older than max_policy_lag versions (usually dropped, not rejected: caller decides)
};
inline constexpr std::size_t kRejectReasonCount = 11;

// Stable snake_case name, used as a log word and a metric key ("rejected/wrong_length").
[[nodiscard]] std::string_view to_string(RejectReason reason);

struct ValidationError {
  RejectReason reason;
  std::string detail;  // names the field and the offending value or index
};

using Validation = std::optional<ValidationError>;  // nullopt = accepted

// Bounds on a trajectory chunk; a sample over any of them is kOversized.
struct ChunkLimits {
  std::uint32_t max_steps = 4096;             // T
  std::uint32_t max_envs = 1024;              // N
  std::size_t max_payload_bytes = 64u << 20;  // all arrays together, as received
  std::size_t max_episodes = 1u << 16;        // EpisodeStat entries
  // Expected observation shape; 0 = accept any (non-zero) size.
  std::uint32_t obs_channels = 0;
  std::uint32_t obs_height = 0;
  std::uint32_t obs_width = 0;
  bool hints = false;  // the run's policy has an action prior: every chunk carries [T*N] hints, else none
};

inline constexpr std::size_t kMaxIdLength = 256;
inline constexpr std::uint32_t kMaxPredictSide = 4096;

[[nodiscard]] Validation validate_chunk(const TrajectoryChunk& chunk, const ChunkLimits& limits);
[[nodiscard]] Validation validate_weights(const PolicyWeights& weights, std::size_t max_params = 1u << 28);
[[nodiscard]] Validation validate_predict_request(const PredictRequest& request);
[[nodiscard]] Validation validate_predict_reply(const PredictReply& reply);

// Policy-lag range check: `chunk_version` against the learner's current version.
// lag = current - chunk; kFuturePolicy if chunk > current, kStalePolicy if lag > max_lag.
[[nodiscard]] Validation check_policy_version(std::uint64_t chunk_version, std::uint64_t current_version,
                                              std::uint64_t max_lag);

// Per-reason counts, for the learner's status and logs.
class RejectCounters {
 public:
  void add(RejectReason reason) { ++counts_[static_cast<std::size_t>(reason)]; }
  [[nodiscard]] std::uint64_t count(RejectReason reason) const { return counts_[static_cast<std::size_t>(reason)]; }
  [[nodiscard]] std::uint64_t total() const;
  // "wrong_length=2 non_finite=1" (non-zero reasons only), for a log line.
  [[nodiscard]] std::string summary() const;

 private:
  std::array<std::uint64_t, kRejectReasonCount> counts_{};
};

}  // namespace surveyor::wire
