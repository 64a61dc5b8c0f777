// Pub/sub through the typed Writer/Reader: every message type round-trips between two participants of
// one process; transient-local weights reach a late joiner; partitions keep runs apart.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/topics.hpp"
#include "common/wire/validation.hpp"
#include "tests/common/dds/dds_test_support.hpp"
#include "tests/common/wire/sample_messages.hpp"

namespace surveyor::dds {
namespace {

using namespace std::chrono_literals;
using testing::kWait;
using testing::private_run_name;
using testing::take_at_least;
namespace sample = wire::testing;

// Two participants ("learner" and "actor" sides) in one private run.
class PubSub : public ::testing::Test {
 protected:
  Participant publisher_side_;
  Participant subscriber_side_;
  RunScope pub_run_{publisher_side_, private_run_name()};
  RunScope sub_run_{subscriber_side_, private_run_name()};
};

template <class Binding>
void expect_round_trip(const RunScope& pub_run, const RunScope& sub_run, const Qos& qos,
                       const typename Binding::Message& message, TakeMode mode = TakeMode::kLoan) {
  Reader<Binding> reader(sub_run, qos, mode);
  Writer<Binding> writer(pub_run, qos);
  ASSERT_TRUE(writer.wait_for_readers(1, kWait));
  writer.publish(message);
  const auto got = take_at_least(reader, 1, kWait);
  ASSERT_EQ(got.size(), 1U) << Binding::kName;
  EXPECT_EQ(got[0], message) << Binding::kName;
}

TEST_F(PubSub, WeightsRoundTrip) {
  expect_round_trip<wire::WeightsTopic>(pub_run_, sub_run_, weights_qos(), sample::sample_weights());
}

TEST_F(PubSub, TrajectoryChunkRoundTrip) {
  expect_round_trip<wire::TrajectoryTopic>(pub_run_, sub_run_, trajectory_qos(), sample::sample_chunk("a0", 1));
}

TEST_F(PubSub, TrajectoryChunkRoundTripIntoPreallocatedSamples) {
  expect_round_trip<wire::TrajectoryTopic>(pub_run_, sub_run_, trajectory_qos(), sample::sample_chunk("a0", 2),
                                           TakeMode::kPreallocated);
}

TEST_F(PubSub, LearnerStatusRoundTrip) {
  expect_round_trip<wire::LearnerStatusTopic>(pub_run_, sub_run_, status_qos(),
                                              sample::sample_learner_status(pub_run_.run()));
}

TEST_F(PubSub, ActorStatusRoundTrip) {
  expect_round_trip<wire::ActorStatusTopic>(pub_run_, sub_run_, status_qos(), sample::sample_actor_status("a0"));
}

TEST_F(PubSub, PredictRequestAndReplyRoundTrip) {
  expect_round_trip<wire::PredictRequestTopic>(pub_run_, sub_run_, request_reply_qos(),
                                               sample::sample_predict_request("eval-1", 9));
  expect_round_trip<wire::PredictReplyTopic>(pub_run_, sub_run_, request_reply_qos(),
                                             sample::sample_predict_reply("eval-1", 9));
}

TEST_F(PubSub, PreallocatedTakesReuseSamplesAcrossManyMessagesOfDifferentSizes) {
  const Qos qos = trajectory_qos({.max_samples = 64, .max_samples_per_actor = 64});  // room for all 40
  Reader<wire::TrajectoryTopic> reader(sub_run_, qos, TakeMode::kPreallocated);
  Writer<wire::TrajectoryTopic> writer(pub_run_, qos);
  ASSERT_TRUE(writer.wait_for_readers(1, kWait));
  std::vector<wire::TrajectoryChunk> sent;
  for (std::uint64_t seq = 0; seq < 40; ++seq) {  // more than one take batch, shrinking and growing
    const auto s = static_cast<std::uint32_t>(seq);
    sent.push_back(sample::sample_chunk("a0", seq, 1 + s % 5, 2, 4 + 4 * (s % 3)));
    writer.publish(sent.back());
  }
  EXPECT_EQ(take_at_least(reader, sent.size(), kWait), sent);
}

TEST_F(PubSub, MalformedChunksArriveAndAreRejectedByValidation) {
  Reader<wire::TrajectoryTopic> reader(sub_run_, trajectory_qos());
  Writer<wire::TrajectoryTopic> writer(pub_run_, trajectory_qos());
  ASSERT_TRUE(writer.wait_for_readers(1, kWait));
  auto nan_reward = sample::sample_chunk("a0", 0);
  nan_reward.rewards[1] = std::numeric_limits<float>::quiet_NaN();
  auto short_actions = sample::sample_chunk("a0", 1);
  short_actions.actions.pop_back();
  auto oversized = sample::sample_chunk("a0", 2, 64, 2);
  writer.publish(nan_reward);
  writer.publish(short_actions);
  writer.publish(oversized);
  writer.publish(sample::sample_chunk("a0", 3));
  const auto got = take_at_least(reader, 4, kWait);
  ASSERT_EQ(got.size(), 4U);
  wire::ChunkLimits limits;
  limits.max_steps = 32;
  wire::RejectCounters rejects;
  std::vector<std::uint64_t> accepted;
  for (const auto& c : got) {
    if (const auto bad = wire::validate_chunk(c, limits)) rejects.add(bad->reason);
    else accepted.push_back(c.chunk_seq);
  }
  EXPECT_EQ(accepted, std::vector<std::uint64_t>{3});
  EXPECT_EQ(rejects.summary(), "oversized=1 wrong_length=1 non_finite=1");
}

TEST_F(PubSub, LateJoinerGetsExactlyTheLatestWeights) {
  Writer<wire::WeightsTopic> writer(pub_run_, weights_qos());
  for (std::uint64_t v = 1; v <= 5; ++v) writer.publish(sample::sample_weights(v));
  // The reader is created after all five versions were written; transient-local + keep-last 1 keeps v5.
  Reader<wire::WeightsTopic> late(sub_run_, weights_qos());
  const auto got = take_at_least(late, 1, kWait);
  ASSERT_EQ(got.size(), 1U);
  EXPECT_EQ(got[0].version, 5U);
  EXPECT_EQ(got[0], sample::sample_weights(5));
  EXPECT_FALSE(late.wait_for_data(200ms)) << "only the latest version may be delivered";
}

TEST_F(PubSub, TwoRunsDoNotExchangeSamples) {
  const RunScope other_run(subscriber_side_, private_run_name("-other"));
  Reader<wire::ActorStatusTopic> same(sub_run_, status_qos());
  Reader<wire::ActorStatusTopic> other(other_run, status_qos());
  Writer<wire::ActorStatusTopic> writer(pub_run_, status_qos());
  ASSERT_TRUE(writer.wait_for_readers(1, kWait));
  writer.publish(sample::sample_actor_status("a0"));
  EXPECT_EQ(take_at_least(same, 1, kWait).size(), 1U);
  // Matching is decided at discovery, which is over once `same` matched: the other run's reader never will.
  EXPECT_EQ(writer.matched_readers(), 1U);
  EXPECT_EQ(other.matched_writers(), 0U);
  EXPECT_FALSE(other.wait_for_data(200ms));
}

TEST_F(PubSub, ReaderSeesWritersComeAndGo) {
  Reader<wire::ActorStatusTopic> reader(sub_run_, status_qos());
  {
    Writer<wire::ActorStatusTopic> writer(pub_run_, status_qos());
    ASSERT_TRUE(reader.wait_for_writers([](const auto& r) { return r.matched_writers() == 1; }, kWait));
    EXPECT_TRUE(reader.wait_for_writers([](const auto& r) { return r.alive_writers() == 1; }, kWait));
  }
  EXPECT_TRUE(reader.wait_for_writers([](const auto& r) { return r.matched_writers() == 0; }, kWait));
}

}  // namespace
}  // namespace surveyor::dds
