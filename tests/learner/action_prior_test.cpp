// The frontier action prior (PpoConfig::frontier_prior): the policy adds the weight at the hinted move, the
// envs' hints are the frontier planner's moves (also after a restore and on any thread count), the PPO update
// applies the same prior the rollout sampled under, and an untrained policy with the prior plans as the
// frontier planner does.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/maps/generate.hpp"
#include "common/planning/episode.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/rl/rollout_worker.hpp"
#include "learner/checkpoint.hpp"
#include "learner/policy_planner.hpp"
#include "learner/ppo_learner.hpp"
#include "tests/learner/ppo_test_support.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::learner {
namespace {

PpoConfig prior_config(float weight) {
  PpoConfig c = testing::small_ppo_config(3, 16, 11);
  c.frontier_prior = weight;
  return c;
}

std::vector<Map> d1_maps(int n) { return maps::generate_map_set(maps::MapKind::kD1, n, 100).maps; }

TEST(ActionPrior, AddsTheWeightAtTheHintedMoveOnly) {
  const PpoConfig c = prior_config(3.0F);
  auto hinted = make_policy(c, 1);
  auto plain = make_policy(prior_config(0.0F), 1);  // same seed: same weights
  const std::vector<std::uint8_t> obs(2 * static_cast<std::size_t>(hinted->observation().bytes()), 15);
  const std::vector<std::uint8_t> hints{2, rl::kNoHint};
  const std::vector<float> raw(plain->forward(obs, 2).begin(), plain->forward(obs, 2).end());
  const std::span<const float> out = hinted->forward(obs, 2, hints);
  ASSERT_EQ(out.size(), raw.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const float expected = raw[i] + (i == 2 ? 3.0F : 0.0F);  // sample 0, move 2; sample 1 has no hint
    EXPECT_FLOAT_EQ(out[i], expected) << "output " << i;
  }
  // The weight-0 policy ignores hints; the hinted one needs one valid hint per observation.
  EXPECT_FLOAT_EQ(plain->forward(obs, 2, hints)[2], raw[2]);
  EXPECT_THROW((void)hinted->forward(obs, 2), std::invalid_argument);
  const std::vector<std::uint8_t> bad{2, 9};
  EXPECT_THROW((void)hinted->forward(obs, 2, bad), std::invalid_argument);
  EXPECT_THROW(
      rl::Policy(std::make_unique<models::ActorCritic>(models::ActorCriticConfig{}), hinted->observation(), -1.0F),
      std::invalid_argument);
}

// KL(pi || prior) is 0 at the prior, and its gradient is the finite difference of the KL; a sample without a
// hint adds nothing.
TEST(ActionPrior, PriorKlAndItsGradient) {
  auto policy = make_policy(prior_config(5.0F), 1);
  std::vector<float> out(2 * rl::kNetOutputs, 0.0F);
  const std::vector<std::uint8_t> hints{3, rl::kNoHint};
  policy->add_prior(out, hints);  // network logits 0: pi is the prior
  std::vector<float> grad(out.size(), 0.0F);
  EXPECT_NEAR(policy->add_prior_kl(out, hints, 1.0F, grad), 0.0, 1e-6);
  for (const float g : grad) EXPECT_NEAR(g, 0.0F, 1e-6F);

  const std::vector<float> logits{0.3F, -1.2F, 0.7F, 5.4F, 0.0F, 2.1F, -0.5F, 1.0F, 9.0F,  // 9: the value, untouched
                                  1.0F, 2.0F,  3.0F, 4.0F, 5.0F, 6.0F, 7.0F,  8.0F, 9.0F};
  const std::vector<std::uint8_t> off_prior{1, rl::kNoHint};  // pi puts most mass on move 3, the prior on 1
  auto kl = [&](const std::vector<float>& z) {
    std::vector<float> unused(z.size(), 0.0F);
    return policy->add_prior_kl(z, off_prior, 1.0F, unused);
  };
  std::fill(grad.begin(), grad.end(), 0.0F);
  const double at = policy->add_prior_kl(logits, off_prior, 2.0F, grad);  // coef 2
  EXPECT_GT(at, 1.0);
  EXPECT_NEAR(at, kl(logits), 1e-9);
  for (std::size_t j = 0; j < logits.size(); ++j) {
    std::vector<float> up = logits, down = logits;
    up[j] += 1e-3F;
    down[j] -= 1e-3F;
    const double numeric = 2.0 * (kl(up) - kl(down)) / 2e-3;  // coef 2
    EXPECT_NEAR(grad[j], numeric, 1e-3) << "logit " << j;
  }
  EXPECT_EQ(grad[8], 0.0F);                                                // the value
  for (std::size_t j = 9; j < grad.size(); ++j) EXPECT_EQ(grad[j], 0.0F);  // the unhinted sample
}

// Driving one env with its own hints from the map's start is the frontier planner's episode, move for move.
TEST(ActionPrior, HintsAreTheFrontierPlannersMoves) {
  const std::vector<Map> maps = d1_maps(1);
  PpoConfig c = prior_config(5.0F);
  rl::VecEnvConfig v = vec_env_config(c, 1, 3);
  v.random_start = false;
  rl::VecEnv envs(v, maps);
  const std::vector<std::uint8_t> expected = frontier_moves(maps[0], v.env, hint_planner_config(c));
  std::vector<std::uint8_t> taken;
  std::vector<rl::EpisodeStats> finished;
  std::vector<int> action(1);
  std::vector<float> reward(1), done(1);
  while (finished.empty()) {
    ASSERT_EQ(envs.hints().size(), 1U);
    ASSERT_NE(envs.hints()[0], rl::kNoHint);
    action[0] = envs.hints()[0];
    taken.push_back(envs.hints()[0]);
    envs.step(action, reward, done, finished);
  }
  EXPECT_EQ(taken, expected);
  EXPECT_TRUE(finished[0].success);
}

// A restored VecEnv asks its planners along the replayed episode, so its hints (and later ones) are the
// uninterrupted VecEnv's; and the envs step the same on one thread or two.
TEST(ActionPrior, RestoreAndThreadsKeepTheHints) {
  const std::vector<Map> maps = d1_maps(2);
  PpoConfig c = prior_config(5.0F);
  c.env_threads = 2;
  rl::VecEnv two(vec_env_config(c, 3, 9), maps);
  c.env_threads = 1;
  rl::VecEnv one(vec_env_config(c, 3, 9), maps);
  std::vector<int> actions(3);
  std::vector<float> rewards(3), dones(3);
  std::vector<rl::EpisodeStats> finished;
  auto step_both = [&](int t, rl::VecEnv& a, rl::VecEnv& b) {
    for (int i = 0; i < 3; ++i) actions[static_cast<std::size_t>(i)] = (t * 5 + i * 3) % 8;
    a.step(actions, rewards, dones, finished);
    b.step(actions, rewards, dones, finished);
  };
  auto same = [](const rl::VecEnv& a, const rl::VecEnv& b) {
    return std::ranges::equal(a.hints(), b.hints()) && std::ranges::equal(a.observations(), b.observations());
  };
  for (int t = 0; t < 30; ++t) {
    step_both(t, two, one);
    ASSERT_TRUE(same(two, one)) << "step " << t;
  }
  rl::VecEnv restored(vec_env_config(c, 3, 9), maps);
  restored.restore(one.snapshot());
  EXPECT_TRUE(same(restored, one));
  for (int t = 30; t < 60; ++t) {
    step_both(t, restored, one);
    ASSERT_TRUE(same(restored, one)) << "step " << t;
  }
}

// The update computes its log-probabilities with the prior the rollout was sampled under: before the first
// step of a one-minibatch update, pi / pi_old is exactly 1 (old_approx_kl 0, nothing clipped). Dropping the
// hints from the chunk shows what a learner without the prior would see.
TEST(ActionPrior, TheUpdateAppliesTheRolloutsPrior) {
  PpoConfig c = prior_config(5.0F);
  c.num_minibatches = 1;
  c.update_epochs = 1;
  auto policy = make_policy(c, 1);
  const std::vector<Map> maps = d1_maps(1);
  rl::RolloutWorker worker("w", vec_env_config(c, c.num_envs, c.seed), maps, *policy, c.seed);
  rl::RolloutChunk chunk;
  worker.collect(c.num_steps, 0, chunk);
  ASSERT_EQ(chunk.hints.size(), chunk.transitions());
  EXPECT_GT(std::ranges::count_if(chunk.hints, [](std::uint8_t h) { return h < rl::kNumActions; }), 0);

  auto check_policy = make_policy(c, 1);
  PpoLearner learner(c, *check_policy, 1);
  const UpdateMetrics m = learner.update(std::span(&chunk, 1), 1, 10);
  EXPECT_NEAR(m.loss.old_approx_kl, 0.0, 1e-6);
  EXPECT_EQ(m.loss.clipfrac, 0.0);

  rl::RolloutChunk unhinted = chunk;
  std::ranges::fill(unhinted.hints, rl::kNoHint);
  auto other_policy = make_policy(c, 1);
  PpoLearner other(c, *other_policy, 1);
  EXPECT_GT(other.update(std::span(&unhinted, 1), 1, 10).loss.old_approx_kl, 0.5);

  unhinted.hints.clear();
  EXPECT_THROW((void)other.update(std::span(&unhinted, 1), 1, 10), std::invalid_argument);
}

// Untrained (logits near zero), the greedy policy with the prior takes the frontier planner's every move.
TEST(ActionPrior, AnUntrainedGreedyPolicyPlansAsTheFrontierPlanner) {
  const std::vector<Map> maps = d1_maps(2);
  sim::EnvConfig env;
  env.target_exposure = 0.98;
  PolicyPlanner ppo(make_policy(prior_config(5.0F), 1), PolicyPlannerOptions{});
  planning::FrontierPlanner frontier(planning::FrontierConfig{});
  for (const Map& map : maps) {
    const planning::EpisodeRecord a = planning::run_episode(ppo, map, env);
    const planning::EpisodeRecord b = planning::run_episode(frontier, map, env);
    EXPECT_EQ(a.path, b.path) << map.name;
    EXPECT_TRUE(a.success);
  }
  EXPECT_NE(ppo.name().find("frontier prior 5"), std::string::npos) << ppo.name();
}

TEST(ActionPrior, ConfigNamesTheBadField) {
  auto message = [](const PpoConfig& c) { return testing::validation_message(c); };
  PpoConfig c;
  c.frontier_prior = -1.0F;
  EXPECT_NE(message(c).find("'frontier_prior' = -1"), std::string::npos) << message(c);
  c.frontier_prior = 5.0F;
  c.env_threads = 0;
  EXPECT_NE(message(c).find("'env_threads' = 0"), std::string::npos) << message(c);
  c.env_threads = 1;
  c.prior_kl_coef = 1.0F;
  c.frontier_prior = 0.0F;
  EXPECT_NE(message(c).find("'prior_kl_coef' = 1 needs frontier_prior"), std::string::npos) << message(c);
  c.frontier_prior = 60.0F;
  c.prior_kl_coef = 0.0F;
  EXPECT_NE(message(c).find("'frontier_prior' = 60 is outside [0, 50]"), std::string::npos) << message(c);
  c.frontier_prior = 5.0F;
  c.prior_kl_coef = 101.0F;
  EXPECT_NE(message(c).find("'prior_kl_coef' = 101 is outside [0, 100]"), std::string::npos) << message(c);
}

// A VecEnv with no stepping thread, or a hinted policy on envs without a hint planner, is refused by name.
TEST(ActionPrior, MisconfiguredEnvsAndWorkersAreRefused) {
  const std::vector<Map> maps{testing::empty_room(20, 14)};
  PpoConfig c = prior_config(5.0F);
  rl::VecEnvConfig v = vec_env_config(c, 2, 1);
  v.threads = 0;
  try {
    rl::VecEnv envs(v, maps);
    ADD_FAILURE() << "a VecEnv with 0 threads was built";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threads = 0"), std::string::npos) << e.what();
  }
  auto hinted = make_policy(c, 1);
  rl::RolloutWorker worker("w", vec_env_config(prior_config(0.0F), 2, 1), maps, *hinted, 1);
  rl::RolloutChunk chunk;
  try {
    worker.collect(4, 0, chunk);
    ADD_FAILURE() << "a hinted policy collected on envs without hints";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no hint planner"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace surveyor::learner
