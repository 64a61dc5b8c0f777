// The imitation warm start: demonstrations are the frontier planner's moves on seeded envs, and behaviour
// cloning makes the policy agree with them.
#include "learner/imitation.hpp"

#include <gtest/gtest.h>

#include "learner/checkpoint.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::learner {
namespace {

PpoConfig tiny() {
  PpoConfig c;
  c.obs_window = 64;
  c.obs_output = 64;
  c.num_envs = 2;
  c.num_steps = 16;
  c.num_minibatches = 2;
  c.max_steps = 60;
  c.threads = 1;
  c.bc_steps = 240;
  c.bc_epochs = 15;
  c.learning_rate = 1e-3;
  c.log_every_seconds = 1e9;
  return c;
}

TEST(Imitation, DemonstrationsAreSeededAndHaveDiscountedReturns) {
  const PpoConfig c = tiny();
  const std::vector<Map> maps{
      testing::map_from_ascii({"            ", " S.....#... ", " ...#...... ", " ......#... ", "            "}),
      testing::empty_room(14, 9)};
  const Demonstrations a = collect_demonstrations(c, maps, 5);
  const Demonstrations b = collect_demonstrations(c, maps, 5);
  ASSERT_EQ(a.size(), 240U);
  EXPECT_EQ(a.observations.size(), 240U * 64 * 64);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.returns, b.returns);
  EXPECT_GT(a.episodes, 0);
  EXPECT_EQ(a.successes, a.episodes) << "the frontier planner maps these small rooms";
  for (int x : a.actions) {
    EXPECT_GE(x, 0);
    EXPECT_LT(x, rl::kNumActions);
  }
}

TEST(Imitation, BehaviourCloningMakesThePolicyAgreeWithThePlanner) {
  const PpoConfig c = tiny();
  const std::vector<Map> maps{testing::empty_room(14, 9), testing::empty_room(9, 16)};
  const Demonstrations demos = collect_demonstrations(c, maps, 9);
  auto policy = make_policy(c, 1);
  PpoConfig one = c;
  one.bc_epochs = 1;
  const ImitationMetrics first = train_imitation(one, demos, *policy, 1);
  const ImitationMetrics last = train_imitation(c, demos, *policy, 2);
  EXPECT_LT(last.cross_entropy, 0.6 * first.cross_entropy) << first.cross_entropy << " -> " << last.cross_entropy;
  EXPECT_GT(last.accuracy, 0.7);
  EXPECT_LT(last.value_loss, first.value_loss);
}

TEST(Imitation, DaggerLabelsThePlannersMovesOnStatesThePolicyDrivesTo) {
  const PpoConfig c = tiny();
  const std::vector<Map> maps{testing::empty_room(14, 9), testing::empty_room(9, 16)};
  auto policy = make_policy(c, 1);
  const Demonstrations expert = collect_demonstrations(c, maps, 4);
  const Demonstrations dagger = collect_demonstrations(c, maps, 4, policy.get());
  const Demonstrations again = collect_demonstrations(c, maps, 4, policy.get());
  ASSERT_EQ(dagger.size(), expert.size());
  EXPECT_EQ(dagger.actions, again.actions);  // seeded
  // The untrained policy walks elsewhere than the planner, so the states (and their labels) differ.
  EXPECT_NE(dagger.observations, expert.observations);
  Demonstrations all = expert;
  append(all, dagger);
  EXPECT_EQ(all.size(), 2 * expert.size());
  EXPECT_EQ(all.episodes, expert.episodes + dagger.episodes);
}

TEST(Imitation, RefusesDemonstrationsOfAnotherObservationSize) {
  const PpoConfig c = tiny();
  auto policy = make_policy(c, 1);
  Demonstrations d;
  d.observation_size = 32 * 32;
  d.observations.resize(32 * 32);
  d.actions = {1};
  d.returns = {0.0F};
  EXPECT_THROW((void)train_imitation(c, d, *policy, 1), std::invalid_argument);
  EXPECT_THROW((void)train_imitation(c, Demonstrations{}, *policy, 1), std::invalid_argument);
}

TEST(Imitation, ConfigRejectsNegativeBudgets) {
  PpoConfig c = tiny();
  c.bc_steps = -1;
  EXPECT_THROW(validate(c), std::invalid_argument);
  c = tiny();
  c.bc_epochs = 0;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::learner
