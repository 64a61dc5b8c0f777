// Each malformed case is rejected with its own reason; the valid samples pass.
#include "common/wire/validation.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <set>
#include <string>

#include "tests/common/wire/sample_messages.hpp"

namespace surveyor::wire {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Applies `mutate` to a valid chunk and returns the verdict.
Validation chunk_with(const std::function<void(TrajectoryChunk&)>& mutate, const ChunkLimits& limits = {}) {
  TrajectoryChunk c = testing::sample_chunk("a0", 1);
  mutate(c);
  return validate_chunk(c, limits);
}

void expect_reason(const Validation& v, RejectReason reason, const std::string& detail_part = "") {
  ASSERT_TRUE(v.has_value()) << "accepted, expected " << to_string(reason);
  EXPECT_EQ(v->reason, reason) << to_string(v->reason) << ": " << v->detail;
  EXPECT_NE(v->detail.find(detail_part), std::string::npos) << v->detail;
}

TEST(ValidateChunk, AcceptsAWellFormedChunk) {
  EXPECT_FALSE(chunk_with([](TrajectoryChunk&) {}).has_value());
  ChunkLimits exact;
  exact.obs_channels = 1;
  exact.obs_height = 8;
  exact.obs_width = 8;
  EXPECT_FALSE(chunk_with([](TrajectoryChunk&) {}, exact).has_value());
}

TEST(ValidateChunk, RejectsWrongLengthsNamingTheField) {
  expect_reason(chunk_with([](auto& c) { c.rewards.pop_back(); }), RejectReason::kWrongLength, "rewards");
  expect_reason(chunk_with([](auto& c) { c.actions.push_back(0); }), RejectReason::kWrongLength, "actions");
  expect_reason(chunk_with([](auto& c) { c.log_probs.clear(); }), RejectReason::kWrongLength, "log_probs");
  expect_reason(chunk_with([](auto& c) { c.values.pop_back(); }), RejectReason::kWrongLength, "values");
  expect_reason(chunk_with([](auto& c) { c.dones.pop_back(); }), RejectReason::kWrongLength, "dones");
  expect_reason(chunk_with([](auto& c) { c.moves.pop_back(); }), RejectReason::kWrongLength, "moves");
  expect_reason(chunk_with([](auto& c) { c.bootstrap_values.push_back(0); }), RejectReason::kWrongLength, "bootstrap");
  expect_reason(chunk_with([](auto& c) { c.observations.pop_back(); }), RejectReason::kWrongLength, "observations");
  // Raw encoding declared but palette-sized payload.
  expect_reason(chunk_with([](auto& c) { c.obs_encoding = ObservationEncoding::kRawU8; }), RejectReason::kWrongLength,
                "observations");
}

TEST(ValidateChunk, RejectsNonFiniteRewardsValuesAndLogProbs) {
  expect_reason(chunk_with([](auto& c) { c.rewards[3] = kNaN; }), RejectReason::kNonFinite, "rewards[3]");
  expect_reason(chunk_with([](auto& c) { c.values[0] = kInf; }), RejectReason::kNonFinite, "values[0]");
  expect_reason(chunk_with([](auto& c) { c.log_probs[1] = -kInf; }), RejectReason::kNonFinite, "log_probs[1]");
  expect_reason(chunk_with([](auto& c) { c.bootstrap_values[1] = kNaN; }), RejectReason::kNonFinite, "bootstrap");
  expect_reason(chunk_with([](auto& c) { c.episodes[0].episode_return = kNaN; }), RejectReason::kNonFinite,
                "episodes[0]");
}

TEST(ValidateChunk, RejectsActionsOfEightOrMore) {
  expect_reason(chunk_with([](auto& c) { c.actions[2] = kNumActions; }), RejectReason::kBadAction, "actions[2] is 8");
  expect_reason(chunk_with([](auto& c) { c.actions[0] = 255; }), RejectReason::kBadAction);
}

// A run with an action prior expects [T*N] hints, each a move or kNoHint; a run without one, none.
TEST(ValidateChunk, HintsMatchTheRunsPrior) {
  const ChunkLimits hinted{.hints = true};
  auto with_hints = [](TrajectoryChunk& c) {
    c.hints.assign(c.transitions(), 3);
    c.hints[0] = kNoHint;
  };
  EXPECT_FALSE(chunk_with(with_hints, hinted).has_value());
  expect_reason(chunk_with(with_hints), RejectReason::kWrongLength, "hints");
  expect_reason(chunk_with([](auto&) {}, hinted), RejectReason::kWrongLength, "hints");
  expect_reason(chunk_with(
                    [&](TrajectoryChunk& c) {
                      with_hints(c);
                      c.hints[2] = 8;
                    },
                    hinted),
                RejectReason::kBadAction, "hints[2] is 8");
}

TEST(ValidateChunk, RejectsOutOfRangeValues) {
  expect_reason(chunk_with([](auto& c) { c.dones[0] = 2; }), RejectReason::kBadValue, "dones[0]");
  expect_reason(chunk_with([](auto& c) { c.moves[1] = 0; }), RejectReason::kBadValue, "moves[1] is 0");
  expect_reason(chunk_with([](auto& c) { c.log_probs[0] = 0.5F; }), RejectReason::kBadValue, "log_probs[0]");
  expect_reason(chunk_with([](auto& c) { c.episodes[1].final_exposure = 1.5F; }), RejectReason::kBadValue,
                "final_exposure");
}

TEST(ValidateChunk, RejectsBadEncodingAndShapes) {
  expect_reason(chunk_with([](auto& c) { c.obs_encoding = static_cast<ObservationEncoding>(7); }),
                RejectReason::kBadEncoding);
  expect_reason(chunk_with([](auto& c) { c.num_envs = 0; }), RejectReason::kBadShape);
  expect_reason(chunk_with([](auto& c) { c.obs_width = 0; }), RejectReason::kBadShape, "obs_width");
  ChunkLimits limits;
  limits.obs_height = 84;
  expect_reason(chunk_with([](auto&) {}, limits), RejectReason::kBadShape, "obs_height is 8, expected 84");
  expect_reason(chunk_with([](auto& c) { c.actor_id.clear(); }), RejectReason::kBadId);
  expect_reason(chunk_with([](auto& c) { c.actor_id.assign(kMaxIdLength + 1, 'x'); }), RejectReason::kBadId);
}

TEST(ValidateChunk, RejectsOversizedChunks) {
  ChunkLimits limits;
  limits.max_steps = 3;  // the sample has 4
  expect_reason(chunk_with([](auto&) {}, limits), RejectReason::kOversized, "num_steps");
  limits = {};
  limits.max_payload_bytes = 64;
  expect_reason(chunk_with([](auto&) {}, limits), RejectReason::kOversized, "payload");
  // A hostile shape whose cell count would overflow size_t is oversized, not a crash.
  expect_reason(chunk_with([](auto& c) {
                  c.obs_channels = c.obs_height = c.obs_width = std::numeric_limits<std::uint32_t>::max();
                }),
                RejectReason::kOversized, "cells");
}

TEST(CheckPolicyVersion, ClassifiesFreshStaleAndFutureVersions) {
  EXPECT_FALSE(check_policy_version(10, 10, 2).has_value());
  EXPECT_FALSE(check_policy_version(8, 10, 2).has_value());
  expect_reason(check_policy_version(7, 10, 2), RejectReason::kStalePolicy, "lags by 3");
  expect_reason(check_policy_version(11, 10, 2), RejectReason::kFuturePolicy);
}

TEST(ValidateWeights, AcceptsConsistentWeightsAndRejectsEachInconsistency) {
  EXPECT_FALSE(validate_weights(testing::sample_weights()).has_value());
  auto w = testing::sample_weights();
  w.params.pop_back();
  expect_reason(validate_weights(w), RejectReason::kWrongLength, "params");
  w = testing::sample_weights();
  w.params[0] += 1.0F;
  expect_reason(validate_weights(w), RejectReason::kBadChecksum);
  w = testing::sample_weights();
  w.params[2] = kNaN;
  w.checksum = weights_checksum(w.params);
  expect_reason(validate_weights(w), RejectReason::kNonFinite, "params[2]");
  w = testing::sample_weights();
  w.layout[0].shape = {0, 4};
  expect_reason(validate_weights(w), RejectReason::kBadShape, "conv1.weight");
  expect_reason(validate_weights(testing::sample_weights(), 4), RejectReason::kOversized);
}

TEST(ValidatePredict, ChecksSizesAndCellValues) {
  EXPECT_FALSE(validate_predict_request(testing::sample_predict_request("c", 1)).has_value());
  auto rq = testing::sample_predict_request("c", 1);
  rq.cells.pop_back();
  expect_reason(validate_predict_request(rq), RejectReason::kWrongLength, "cells");
  rq = testing::sample_predict_request("c", 1);
  rq.cells[0] = 7;
  expect_reason(validate_predict_request(rq), RejectReason::kBadValue);
  rq = testing::sample_predict_request("", 1);
  expect_reason(validate_predict_request(rq), RejectReason::kBadId);

  EXPECT_FALSE(validate_predict_reply(testing::sample_predict_reply("c", 1)).has_value());
  auto rp = testing::sample_predict_reply("c", 1);
  rp.probabilities.push_back(0);
  expect_reason(validate_predict_reply(rp), RejectReason::kWrongLength, "probabilities");
  rp.status = PredictStatus::kBadRequest;  // error replies carry no map
  EXPECT_FALSE(validate_predict_reply(rp).has_value());
}

TEST(RejectCounters, CountsPerReasonAndSummarisesNonZeroOnes) {
  RejectCounters counters;
  counters.add(RejectReason::kWrongLength);
  counters.add(RejectReason::kWrongLength);
  counters.add(RejectReason::kNonFinite);
  EXPECT_EQ(counters.count(RejectReason::kWrongLength), 2U);
  EXPECT_EQ(counters.total(), 3U);
  EXPECT_EQ(counters.summary(), "wrong_length=2 non_finite=1");
}

TEST(RejectReason, EveryReasonHasADistinctName) {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) names.insert(to_string(static_cast<RejectReason>(i)));
  EXPECT_EQ(names.size(), kRejectReasonCount);
  EXPECT_EQ(names.count("unknown"), 0U);
}

}  // namespace
}  // namespace surveyor::wire
