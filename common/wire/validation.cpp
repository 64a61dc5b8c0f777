#include "common/wire/validation.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <span>

#include "common/wire/checksum.hpp"
#include "common/wire/observation_codec.hpp"

namespace surveyor::wire {
namespace {

ValidationError error(RejectReason reason, std::string detail) { return {reason, std::move(detail)}; }

Validation check_id(std::string_view id, const char* field) {
  if (id.empty()) return error(RejectReason::kBadId, std::string(field) + " is empty");
  if (id.size() > kMaxIdLength) {
    return error(RejectReason::kBadId, std::string(field) + " has " + std::to_string(id.size()) + " characters");
  }
  return std::nullopt;
}

Validation check_length(std::size_t actual, std::size_t expected, const char* field) {
  if (actual == expected) return std::nullopt;
  return error(RejectReason::kWrongLength, std::string(field) + " has " + std::to_string(actual) +
                                               " elements, expected " + std::to_string(expected));
}

Validation check_finite(std::span<const float> values, const char* field) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return error(RejectReason::kNonFinite,
                   std::string(field) + "[" + std::to_string(i) + "] is " + std::to_string(values[i]));
    }
  }
  return std::nullopt;
}

Validation check_expected_dim(std::uint32_t actual, std::uint32_t expected, const char* field) {
  if (actual == 0) return error(RejectReason::kBadShape, std::string(field) + " is 0");
  if (expected != 0 && actual != expected) {
    return error(RejectReason::kBadShape,
                 std::string(field) + " is " + std::to_string(actual) + ", expected " + std::to_string(expected));
  }
  return std::nullopt;
}

std::size_t payload_bytes(const TrajectoryChunk& c) {
  return c.observations.size() + c.actions.size() + c.hints.size() + c.dones.size() +
         sizeof(std::uint16_t) * c.moves.size() +
         sizeof(float) * (c.log_probs.size() + c.values.size() + c.rewards.size() + c.bootstrap_values.size()) +
         sizeof(EpisodeStat) * c.episodes.size();
}

}  // namespace

std::string_view to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::kBadId: return "bad_id";
    case RejectReason::kBadShape: return "bad_shape";
    case RejectReason::kOversized: return "oversized";
    case RejectReason::kBadEncoding: return "bad_encoding";
    case RejectReason::kWrongLength: return "wrong_length";
    case RejectReason::kBadAction: return "bad_action";
    case RejectReason::kBadValue: return "bad_value";
    case RejectReason::kNonFinite: return "non_finite";
    case RejectReason::kBadChecksum: return "bad_checksum";
    case RejectReason::kFuturePolicy: return "future_policy";
    case RejectReason::kStalePolicy: return "stale_policy";
  }
  return "unknown";
}

Validation validate_chunk(const TrajectoryChunk& c, const ChunkLimits& limits) {
  if (auto e = check_id(c.actor_id, "actor_id")) return e;
  if (c.num_steps == 0 || c.num_envs == 0) {
    return error(RejectReason::kBadShape,
                 "num_steps x num_envs is " + std::to_string(c.num_steps) + " x " + std::to_string(c.num_envs));
  }
  if (c.num_steps > limits.max_steps || c.num_envs > limits.max_envs) {
    return error(RejectReason::kOversized,
                 "num_steps x num_envs " + std::to_string(c.num_steps) + " x " + std::to_string(c.num_envs) +
                     " exceeds " + std::to_string(limits.max_steps) + " x " + std::to_string(limits.max_envs));
  }
  if (const std::size_t bytes = payload_bytes(c); bytes > limits.max_payload_bytes) {
    return error(RejectReason::kOversized,
                 "payload " + std::to_string(bytes) + " bytes exceeds " + std::to_string(limits.max_payload_bytes));
  }
  if (c.episodes.size() > limits.max_episodes) {
    return error(RejectReason::kOversized, std::to_string(c.episodes.size()) + " episodes");
  }
  if (auto e = check_expected_dim(c.obs_channels, limits.obs_channels, "obs_channels")) return e;
  if (auto e = check_expected_dim(c.obs_height, limits.obs_height, "obs_height")) return e;
  if (auto e = check_expected_dim(c.obs_width, limits.obs_width, "obs_width")) return e;
  if (c.obs_encoding != ObservationEncoding::kRawU8 && c.obs_encoding != ObservationEncoding::kPalette2Bit) {
    return error(RejectReason::kBadEncoding, "obs_encoding " + std::to_string(static_cast<int>(c.obs_encoding)));
  }
  // T*N*C*H*W of four uint32 fields can overflow size_t: bound it in long double before observation_cells().
  const long double cells = static_cast<long double>(c.transitions()) * c.obs_channels * c.obs_height * c.obs_width;
  if (cells > static_cast<long double>(limits.max_payload_bytes) * 4) {
    return error(RejectReason::kOversized,
                 "observation shape declares " + std::to_string(static_cast<double>(cells)) + " cells");
  }
  const std::size_t n = c.transitions();
  if (auto e = check_length(c.observations.size(), encoded_size(c.obs_encoding, c.observation_cells()), "observations"))
    return e;
  if (auto e = check_length(c.actions.size(), n, "actions")) return e;
  if (auto e = check_length(c.hints.size(), limits.hints ? n : 0, "hints")) return e;
  if (auto e = check_length(c.log_probs.size(), n, "log_probs")) return e;
  if (auto e = check_length(c.values.size(), n, "values")) return e;
  if (auto e = check_length(c.rewards.size(), n, "rewards")) return e;
  if (auto e = check_length(c.dones.size(), n, "dones")) return e;
  if (auto e = check_length(c.moves.size(), n, "moves")) return e;
  if (auto e = check_length(c.bootstrap_values.size(), c.num_envs, "bootstrap_values")) return e;
  for (std::size_t i = 0; i < n; ++i) {
    if (c.actions[i] >= kNumActions) {
      return error(RejectReason::kBadAction, "actions[" + std::to_string(i) + "] is " + std::to_string(c.actions[i]));
    }
    if (!c.hints.empty() && c.hints[i] >= kNumActions && c.hints[i] != kNoHint) {
      return error(RejectReason::kBadAction, "hints[" + std::to_string(i) + "] is " + std::to_string(c.hints[i]));
    }
    if (c.dones[i] > 1) {
      return error(RejectReason::kBadValue, "dones[" + std::to_string(i) + "] is " + std::to_string(c.dones[i]));
    }
    if (c.moves[i] == 0) return error(RejectReason::kBadValue, "moves[" + std::to_string(i) + "] is 0");
  }
  if (auto e = check_finite(c.log_probs, "log_probs")) return e;
  if (auto e = check_finite(c.values, "values")) return e;
  if (auto e = check_finite(c.rewards, "rewards")) return e;
  if (auto e = check_finite(c.bootstrap_values, "bootstrap_values")) return e;
  for (std::size_t i = 0; i < n; ++i) {
    if (c.log_probs[i] > 1e-4F) {
      return error(RejectReason::kBadValue,
                   "log_probs[" + std::to_string(i) + "] is " + std::to_string(c.log_probs[i]) + " > 0");
    }
  }
  for (std::size_t i = 0; i < c.episodes.size(); ++i) {
    const EpisodeStat& s = c.episodes[i];
    if (!std::isfinite(s.episode_return) || !std::isfinite(s.final_exposure)) {
      return error(RejectReason::kNonFinite, "episodes[" + std::to_string(i) + "]");
    }
    if (s.final_exposure < 0.0F || s.final_exposure > 1.0F) {
      return error(RejectReason::kBadValue,
                   "episodes[" + std::to_string(i) + "].final_exposure is " + std::to_string(s.final_exposure));
    }
  }
  return std::nullopt;
}

Validation validate_weights(const PolicyWeights& w, std::size_t max_params) {
  if (w.params.size() > max_params) {
    return error(RejectReason::kOversized,
                 std::to_string(w.params.size()) + " params exceed " + std::to_string(max_params));
  }
  std::size_t declared = 0;
  for (const TensorLayout& t : w.layout) {
    std::size_t count = 1;
    for (const std::uint32_t d : t.shape) {
      if (d == 0 || count > max_params / d) {
        return error(RejectReason::kBadShape, "layout tensor '" + t.name + "' has a zero or oversized dimension");
      }
      count *= d;
    }
    declared += count;
    if (declared > max_params)
      return error(RejectReason::kOversized, "layout declares more than " + std::to_string(max_params) + " params");
  }
  if (auto e = check_length(w.params.size(), declared, "params (sum of layout shapes)")) return e;
  if (auto e = check_finite(w.params, "params")) return e;
  if (const std::uint32_t crc = weights_checksum(w.params); crc != w.checksum) {
    return error(RejectReason::kBadChecksum,
                 "checksum " + std::to_string(w.checksum) + " != CRC-32 of params " + std::to_string(crc));
  }
  return std::nullopt;
}

Validation validate_predict_request(const PredictRequest& r) {
  if (auto e = check_id(r.client_id, "client_id")) return e;
  if (r.width == 0 || r.height == 0 || r.width > kMaxPredictSide || r.height > kMaxPredictSide) {
    return error(RejectReason::kBadShape, "map " + std::to_string(r.width) + " x " + std::to_string(r.height));
  }
  if (auto e = check_length(r.cells.size(), std::size_t{r.width} * r.height, "cells")) return e;
  if (!fits_palette(r.cells)) return error(RejectReason::kBadValue, "cells hold values outside {0, 15, 30, 255}");
  return std::nullopt;
}

Validation validate_predict_reply(const PredictReply& r) {
  if (auto e = check_id(r.client_id, "client_id")) return e;
  if (static_cast<int>(r.status) > static_cast<int>(PredictStatus::kInternalError)) {
    return error(RejectReason::kBadValue, "status " + std::to_string(static_cast<int>(r.status)));
  }
  if (r.status != PredictStatus::kOk) return std::nullopt;
  if (r.width > kMaxPredictSide || r.height > kMaxPredictSide) {
    return error(RejectReason::kBadShape, "map " + std::to_string(r.width) + " x " + std::to_string(r.height));
  }
  return check_length(r.probabilities.size(), std::size_t{r.width} * r.height, "probabilities");
}

Validation check_policy_version(std::uint64_t chunk_version, std::uint64_t current_version, std::uint64_t max_lag) {
  if (chunk_version > current_version) {
    return error(RejectReason::kFuturePolicy, "policy_version " + std::to_string(chunk_version) +
                                                  " is ahead of the learner's " + std::to_string(current_version));
  }
  if (const std::uint64_t lag = current_version - chunk_version; lag > max_lag) {
    return error(RejectReason::kStalePolicy, "policy_version " + std::to_string(chunk_version) + " lags by " +
                                                 std::to_string(lag) + " > max_policy_lag " + std::to_string(max_lag));
  }
  return std::nullopt;
}

std::uint64_t RejectCounters::total() const {
  return std::accumulate(counts_.begin(), counts_.end(), std::uint64_t{0});
}

std::string RejectCounters::summary() const {
  std::string out;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    if (counts_[i] == 0) continue;
    if (!out.empty()) out += ' ';
    out += to_string(static_cast<RejectReason>(i));
    out += '=';
    out += std::to_string(counts_[i]);
  }
  return out;
}

}  // namespace surveyor::wire
