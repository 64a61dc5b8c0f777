// PPO on problems whose answer is known: a one-step bandit, and the shapes of what a rollout produces.
#include "learner/ppo_learner.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/nn/losses/categorical.hpp"
#include "common/rl/rollout_worker.hpp"
#include "learner/checkpoint.hpp"
#include "tests/learner/ppo_test_support.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::learner {
namespace {

PpoConfig small_config() { return testing::small_ppo_config(4, 16, 7); }

double probability_of(rl::Policy& policy, const std::vector<std::uint8_t>& observation, int action) {
  const std::span<const float> out = policy.forward(observation, 1);
  float lp[rl::kNumActions];
  nn::log_softmax(out.subspan(0, rl::kNumActions), lp);
  return std::exp(static_cast<double>(lp[action]));
}

// A contextless bandit: every step is a one-step episode, and only action 3 pays. A few PPO updates on
// samples of the policy itself must raise P(3) well above its uniform start.
TEST(PpoLearner, LearnsABandit) {
  PpoConfig config = small_config();
  config.learning_rate = 1e-3;
  config.anneal_lr = false;
  config.reward_scale = 1.0F;
  auto policy = make_policy(config, 1);
  PpoLearner learner(config, *policy, config.seed);
  const int pixels = policy->observation().bytes();
  const std::vector<std::uint8_t> observation(static_cast<std::size_t>(pixels), 15);
  const double before = probability_of(*policy, observation, 3);
  EXPECT_NEAR(before, 1.0 / 8.0, 0.02);  // near-uniform at initialisation (logit gain 0.01)

  nn::Rng rng(11);
  const int n = 64;
  for (int update = 1; update <= 10; ++update) {
    rl::RolloutChunk chunk;
    chunk.resize(1, n, pixels);
    std::vector<std::uint8_t> batch_obs;
    for (int i = 0; i < n; ++i) batch_obs.insert(batch_obs.end(), observation.begin(), observation.end());
    std::vector<int> actions(n);
    std::vector<float> log_probs(n), values(n);
    policy->act(batch_obs, n, rng, actions, log_probs, values);
    chunk.observations = batch_obs;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      chunk.actions[i] = static_cast<std::uint8_t>(actions[i]);
      chunk.log_probs[i] = log_probs[i];
      chunk.values[i] = values[i];
      chunk.rewards[i] = actions[i] == 3 ? 1.0F : 0.0F;
      chunk.dones[i] = 1.0F;
      chunk.bootstrap_values[i] = 0.0F;
    }
    const UpdateMetrics m = learner.update(std::span(&chunk, 1), update, 10);
    EXPECT_EQ(m.epochs_run, config.update_epochs);
    EXPECT_EQ(m.minibatches, config.update_epochs * config.num_minibatches);
    EXPECT_TRUE(std::isfinite(m.loss.loss));
  }
  const double after = probability_of(*policy, observation, 3);
  EXPECT_GT(after, 0.5) << "P(rewarded action) went from " << before << " to " << after;
}

TEST(PpoLearner, RolloutChunkShapes) {
  const PpoConfig config = small_config();
  auto policy = make_policy(config, 1);
  const std::vector<Map> maps{testing::empty_room(20, 14)};
  rl::RolloutWorker worker("w", vec_env_config(config, config.num_envs, config.seed), maps, *policy, config.seed);
  rl::RolloutChunk chunk;
  worker.collect(config.num_steps, 5, chunk);
  const std::size_t tn = static_cast<std::size_t>(config.num_steps * config.num_envs);
  EXPECT_EQ(chunk.num_steps, config.num_steps);
  EXPECT_EQ(chunk.num_envs, config.num_envs);
  EXPECT_EQ(chunk.policy_version, 5U);
  EXPECT_EQ(chunk.sequence, 0U);
  EXPECT_EQ(chunk.observation_size, 64 * 64);
  EXPECT_EQ(chunk.observations.size(), tn * 64 * 64);
  EXPECT_EQ(chunk.actions.size(), tn);
  EXPECT_EQ(chunk.log_probs.size(), tn);
  EXPECT_EQ(chunk.values.size(), tn);
  EXPECT_EQ(chunk.rewards.size(), tn);
  EXPECT_EQ(chunk.dones.size(), tn);
  EXPECT_EQ(chunk.moves, std::vector<std::uint16_t>(tn, 1));  // move actions: one move per transition
  EXPECT_EQ(chunk.bootstrap_values.size(), static_cast<std::size_t>(config.num_envs));
  for (std::size_t i = 0; i < tn; ++i) {
    EXPECT_LT(chunk.actions[i], rl::kNumActions);
    EXPECT_LE(chunk.log_probs[i], 0.0F);
    EXPECT_TRUE(std::isfinite(chunk.rewards[i]));
  }
  EXPECT_EQ(worker.env_steps(), static_cast<std::int64_t>(tn));
  worker.collect(config.num_steps, 6, chunk);
  EXPECT_EQ(chunk.sequence, 1U);
}

// A learner told to stop mid-update abandons it: parameters, optimiser and shuffling RNG are put back, so
// the next update (or a resume from a checkpoint saved then) is bit-identical to a run that never started the
// abandoned one; an `abandon` that never fires changes nothing.
TEST(PpoLearner, AbandonedUpdateLeavesNoTrace) {
  const PpoConfig config = small_config();
  auto policy_a = make_policy(config, 1);
  auto policy_b = make_policy(config, 1);
  ASSERT_TRUE(std::equal(policy_a->parameters().values().begin(), policy_a->parameters().values().end(),
                         policy_b->parameters().values().begin()));
  const std::vector<Map> maps{testing::empty_room(20, 14)};
  rl::RolloutWorker worker("w", vec_env_config(config, config.num_envs, config.seed), maps, *policy_b, config.seed);
  rl::RolloutChunk first, second;
  worker.collect(config.num_steps, 0, first);
  worker.collect(config.num_steps, 1, second);

  PpoLearner a(config, *policy_a, config.seed);
  PpoLearner b(config, *policy_b, config.seed);
  int asked = 0;
  const std::function<bool()> never = [&] { return ++asked < 0; };
  (void)a.update(std::span(&first, 1), 1, 3, never);
  (void)b.update(std::span(&first, 1), 1, 3);
  EXPECT_EQ(asked, config.update_epochs * config.num_minibatches);  // asked before every minibatch

  int calls = 0;
  const std::function<bool()> third = [&] { return ++calls == 3; };  // two minibatches run, then stop
  const UpdateMetrics abandoned = a.update(std::span(&second, 1), 2, 3, third);
  EXPECT_TRUE(abandoned.abandoned);
  EXPECT_EQ(abandoned.minibatches, 0);
  EXPECT_EQ(calls, 3);
  auto same = [](std::span<const float> x, std::span<const float> y) {
    return x.size() == y.size() && std::equal(x.begin(), x.end(), y.begin());
  };
  EXPECT_TRUE(same(policy_a->parameters().values(), policy_b->parameters().values()));
  EXPECT_TRUE(same(a.optimizer().m(), b.optimizer().m()));
  EXPECT_TRUE(same(a.optimizer().v(), b.optimizer().v()));
  EXPECT_EQ(a.optimizer().steps(), b.optimizer().steps());
  EXPECT_EQ(a.optimizer().lr(), b.optimizer().lr());
  EXPECT_EQ(a.rng().state(), b.rng().state());

  const UpdateMetrics ma = a.update(std::span(&second, 1), 2, 3, never);
  const UpdateMetrics mb = b.update(std::span(&second, 1), 2, 3);
  EXPECT_FALSE(ma.abandoned);
  EXPECT_EQ(ma.loss.loss, mb.loss.loss);
  EXPECT_TRUE(same(policy_a->parameters().values(), policy_b->parameters().values()));
}

// The learner discounts a transition by gamma per move (rl::compute_gae): the same chunk with longer
// transitions gives other value targets, and with gamma = 1 the moves make no difference.
TEST(PpoLearner, DiscountsEachTransitionByItsMoves) {
  const std::vector<Map> maps{testing::empty_room(20, 14)};
  auto value_loss = [&](float gamma, std::uint16_t moves) {
    PpoConfig config = small_config();
    config.gamma = gamma;
    auto policy = make_policy(config, 1);
    rl::RolloutWorker worker("w", vec_env_config(config, config.num_envs, config.seed), maps, *policy, config.seed);
    rl::RolloutChunk chunk;
    worker.collect(config.num_steps, 0, chunk);
    chunk.moves.assign(chunk.transitions(), moves);
    PpoLearner learner(config, *policy, config.seed);
    return learner.update(std::span(&chunk, 1), 1, 1).loss.v_loss;
  };
  EXPECT_NE(value_loss(0.9F, 1), value_loss(0.9F, 4));
  EXPECT_EQ(value_loss(1.0F, 1), value_loss(1.0F, 4));
}

TEST(PpoLearner, RejectsChunksOfTheWrongObservationSize) {
  const PpoConfig config = small_config();
  auto policy = make_policy(config, 1);
  PpoLearner learner(config, *policy, 1);
  rl::RolloutChunk chunk;
  chunk.resize(2, 2, 32 * 32);
  EXPECT_THROW(learner.update(std::span(&chunk, 1), 1, 1), std::invalid_argument);
}

TEST(PpoLearner, RestoreOptimizerRefusesStateOfAnotherSize) {
  const PpoConfig config = small_config();
  auto policy = make_policy(config, 1);
  PpoLearner learner(config, *policy, 1);
  try {
    learner.restore_optimizer(nn::Adam(12));
    FAIL() << "accepted a 12-value optimiser";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("saved optimiser holds 12 values"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace surveyor::learner
