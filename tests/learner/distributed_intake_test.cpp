// The distributed pieces without processes: RL <-> wire conversion of chunks and weights, the learner's
// chunk intake (validation, policy lag, counters, lag histogram) and the combined run config.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "common/rl/rollout_worker.hpp"
#include "learner/checkpoint.hpp"
#include "learner/chunk_intake.hpp"
#include "learner/distributed_config.hpp"
#include "learner/wire_conversion.hpp"
#include "tests/learner/distributed_test_support.hpp"

namespace surveyor::learner {
namespace {

struct Collected {
  RunConfig config = testing::tiny_run_config(4);
  std::vector<Map> maps{testing::empty_room(18, 12)};
  std::unique_ptr<rl::Policy> policy = make_policy(config.ppo, 1);
  rl::RolloutChunk chunk;
  explicit Collected(std::uint64_t version = 3) {
    rl::RolloutWorker worker("actor-1", vec_env_config(config.ppo, 2, 9), maps, *policy, 9);
    worker.collect(config.ppo.num_steps, version, chunk);
    worker.collect(config.ppo.num_steps, version, chunk);  // the second chunk starts mid-episode
  }
  [[nodiscard]] wire::TrajectoryChunk wire_chunk() const {
    wire::TrajectoryChunk w;
    to_wire(chunk, config.ppo.obs_output, w);
    return w;
  }
};

TEST(WireConversion, RolloutChunkSurvivesTheWireAndIsPaletteEncoded) {
  const Collected c;
  const wire::TrajectoryChunk w = c.wire_chunk();
  EXPECT_EQ(w.obs_encoding, wire::ObservationEncoding::kPalette2Bit);
  EXPECT_EQ(w.observations.size(), c.chunk.observations.size() / 4);
  EXPECT_FALSE(wire::validate_chunk(w, chunk_limits(c.config.ppo)).has_value());
  rl::RolloutChunk back;
  from_wire(w, back);
  EXPECT_EQ(back.actor_id, c.chunk.actor_id);
  EXPECT_EQ(back.sequence, 1U);
  EXPECT_EQ(back.policy_version, 3U);
  EXPECT_EQ(back.observations, c.chunk.observations);
  EXPECT_EQ(back.actions, c.chunk.actions);
  EXPECT_EQ(back.log_probs, c.chunk.log_probs);
  EXPECT_EQ(back.values, c.chunk.values);
  EXPECT_EQ(back.rewards, c.chunk.rewards);
  EXPECT_EQ(back.dones, c.chunk.dones);
  EXPECT_EQ(back.moves, c.chunk.moves);
  EXPECT_EQ(back.bootstrap_values, c.chunk.bootstrap_values);
  ASSERT_EQ(back.episodes.size(), c.chunk.episodes.size());
}

TEST(WireConversion, WeightsLoadIntoAnotherPolicyExactly) {
  RunConfig config = testing::tiny_run_config(4);
  auto a = make_policy(config.ppo, 1);
  config.ppo.seed = 99;
  auto b = make_policy(config.ppo, 1);
  ASSERT_FALSE(
      std::equal(a->parameters().values().begin(), a->parameters().values().end(), b->parameters().values().begin()));
  wire::PolicyWeights w;
  weights_to_wire(*a, 7, 6, w);
  EXPECT_EQ(w.params.size(), a->parameters().parameter_count());
  EXPECT_FALSE(wire::validate_weights(w).has_value());
  load_wire_weights(w, *b);
  EXPECT_TRUE(
      std::equal(a->parameters().values().begin(), a->parameters().values().end(), b->parameters().values().begin()));
}

TEST(WireConversion, WeightsOfAnotherArchitectureAreRefusedNamingTheTensor) {
  RunConfig config = testing::tiny_run_config(4);
  auto a = make_policy(config.ppo, 1);
  wire::PolicyWeights w;
  weights_to_wire(*a, 1, 0, w);
  w.layout[0].shape[0] += 1;
  try {
    load_wire_weights(w, *a);
    FAIL() << "expected a layout error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(w.layout[0].name), std::string::npos) << e.what();
  }
}

TEST(ChunkIntake, AcceptsCurrentDropsStaleRejectsFutureAndCountsLag) {
  const Collected c(/*version=*/3);
  ChunkIntake intake(chunk_limits(c.config.ppo), /*max_policy_lag=*/2);
  rl::RolloutChunk out;
  const wire::TrajectoryChunk w = c.wire_chunk();                       // version 3
  EXPECT_EQ(intake.offer(w, 3, out), ChunkIntake::Outcome::kAccepted);  // lag 0
  EXPECT_EQ(out.transitions(), c.chunk.transitions());
  EXPECT_EQ(intake.offer(w, 5, out), ChunkIntake::Outcome::kAccepted);  // lag 2
  EXPECT_EQ(intake.offer(w, 6, out), ChunkIntake::Outcome::kDropped);   // lag 3 > 2
  EXPECT_EQ(intake.offer(w, 2, out), ChunkIntake::Outcome::kRejected);  // from the future
  EXPECT_EQ(intake.accepted(), 2U);
  EXPECT_EQ(intake.dropped(), 1U);
  EXPECT_EQ(intake.rejects().count(wire::RejectReason::kFuturePolicy), 1U);
  const LagHistogram lag = intake.take_update_lag();
  EXPECT_EQ(lag.total(), 2U);
  EXPECT_EQ(lag.min(), 0U);
  EXPECT_EQ(lag.max(), 2U);
  EXPECT_DOUBLE_EQ(lag.mean(), 1.0);
  EXPECT_EQ(intake.update_lag().total(), 0U);  // taken: the next update starts empty
  EXPECT_EQ(intake.total_lag().total(), 2U);
}

TEST(ChunkIntake, MalformedChunksAreRejectedByReasonNeverThrown) {
  const Collected c;
  ChunkIntake intake(chunk_limits(c.config.ppo), 4);
  rl::RolloutChunk out;
  wire::TrajectoryChunk short_actions = c.wire_chunk();
  short_actions.actions.pop_back();
  wire::TrajectoryChunk nan_reward = c.wire_chunk();
  nan_reward.rewards[3] = std::numeric_limits<float>::quiet_NaN();
  wire::TrajectoryChunk oversized = c.wire_chunk();
  oversized.num_steps = 100000;
  wire::TrajectoryChunk wrong_obs = c.wire_chunk();
  wrong_obs.obs_width = 32;
  for (const auto* w : {&short_actions, &nan_reward, &oversized, &wrong_obs}) {
    EXPECT_EQ(intake.offer(*w, 3, out), ChunkIntake::Outcome::kRejected);
  }
  EXPECT_EQ(intake.rejects().count(wire::RejectReason::kWrongLength), 1U);
  EXPECT_EQ(intake.rejects().count(wire::RejectReason::kNonFinite), 1U);
  EXPECT_EQ(intake.rejects().count(wire::RejectReason::kOversized), 1U);
  EXPECT_EQ(intake.rejects().count(wire::RejectReason::kBadShape), 1U);
  EXPECT_EQ(intake.accepted(), 0U);
}

TEST(RunConfig, FileAndOverridesRoundTripAndBadValuesNameTheField) {
  testing::TempDir dir;
  RunConfig c = testing::tiny_run_config(3);
  c.dist.max_policy_lag = 1;
  save_run_config(dir.file("c.json"), c);
  const RunConfig back = load_run_config(dir.file("c.json"), {"--actor_envs=3"});
  EXPECT_EQ(back.ppo.num_envs, 4);
  EXPECT_EQ(back.ppo.obs_scale, c.ppo.obs_scale);
  EXPECT_EQ(back.dist.max_policy_lag, 1);
  EXPECT_EQ(back.dist.actor_envs, 3);
  EXPECT_THROW(
      {
        try {
          (void)load_run_config({}, {"--max_policy_lag=-1"});
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("max_policy_lag"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  try {
    (void)load_run_config(dir.file("missing.yaml"), {});
    FAIL() << "expected an error naming the file";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos) << e.what();
  }
}

// With the frontier action prior the actors' hints travel with the chunk, and the learner's limits expect them.
TEST(WireConversion, TheActionPriorsHintsSurviveTheWire) {
  RunConfig config = testing::tiny_run_config(4);
  config.ppo.frontier_prior = 5.0F;
  const std::vector<Map> maps{testing::empty_room(18, 12)};
  auto policy = make_policy(config.ppo, 1);
  rl::RolloutWorker worker("actor-1", vec_env_config(config.ppo, 2, 9), maps, *policy, 9);
  rl::RolloutChunk chunk;
  worker.collect(config.ppo.num_steps, 1, chunk);
  ASSERT_EQ(chunk.hints.size(), chunk.transitions());
  wire::TrajectoryChunk w;
  to_wire(chunk, config.ppo.obs_output, w);
  EXPECT_FALSE(wire::validate_chunk(w, chunk_limits(config.ppo)).has_value());
  rl::RolloutChunk back;
  from_wire(w, back);
  EXPECT_EQ(back.hints, chunk.hints);
  // A learner of a run without the prior refuses them (and a hinted learner refuses chunks without them).
  EXPECT_TRUE(wire::validate_chunk(w, chunk_limits(testing::tiny_run_config(4).ppo)).has_value());
  w.hints.clear();
  EXPECT_TRUE(wire::validate_chunk(w, chunk_limits(config.ppo)).has_value());
}

}  // namespace
}  // namespace surveyor::learner
