#include "common/rl/gae.hpp"

#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/error_of.hpp"

namespace surveyor::rl {
namespace {

TEST(Gae, MatchesHandComputedValues) {
  // T = 3, N = 1, gamma = 0.5, lambda = 0.5; episode ends after step 1 (index 1).
  const std::vector<float> rewards{1.0F, 2.0F, 3.0F};
  const std::vector<float> values{0.5F, 1.0F, 2.0F};
  const std::vector<float> dones{0.0F, 1.0F, 0.0F};
  const std::vector<float> bootstrap{4.0F};
  std::vector<float> adv(3), ret(3);
  compute_gae(rewards, values, dones, {}, bootstrap, 3, 1, GaeParams{0.5F, 0.5F}, adv, ret);
  // t=2: delta = 3 + 0.5*4 - 2 = 3;                A2 = 3
  // t=1: done, delta = 2 - 1 = 1;                  A1 = 1
  // t=0: delta = 1 + 0.5*1.0 - 0.5 = 1;            A0 = 1 + 0.25 * 1 = 1.25
  EXPECT_FLOAT_EQ(adv[2], 3.0F);
  EXPECT_FLOAT_EQ(adv[1], 1.0F);
  EXPECT_FLOAT_EQ(adv[0], 1.25F);
  EXPECT_FLOAT_EQ(ret[0], 1.75F);
  EXPECT_FLOAT_EQ(ret[2], 5.0F);
}

TEST(Gae, EnvsAreIndependentInTimeMajorLayout) {
  // T = 2, N = 2: env 1 has zero rewards and values, so its advantages are zero whatever env 0 does.
  const std::vector<float> rewards{1.0F, 0.0F, 1.0F, 0.0F};
  const std::vector<float> values{0.0F, 0.0F, 0.0F, 0.0F};
  const std::vector<float> dones{0.0F, 0.0F, 0.0F, 0.0F};
  const std::vector<float> bootstrap{0.0F, 0.0F};
  std::vector<float> adv(4), ret(4);
  compute_gae(rewards, values, dones, {}, bootstrap, 2, 2, GaeParams{1.0F, 1.0F}, adv, ret);
  EXPECT_FLOAT_EQ(adv[0], 2.0F);
  EXPECT_FLOAT_EQ(adv[2], 1.0F);
  EXPECT_FLOAT_EQ(adv[1], 0.0F);
  EXPECT_FLOAT_EQ(adv[3], 0.0F);
}

TEST(Gae, DiscountsADecisionByGammaPerMove) {
  // The first test's rollout with goal decisions of 2, 1 and 3 moves: gamma^k discounts what follows a
  // decision of k moves (bootstrap and the next advantage alike); lambda stays per decision.
  const std::vector<float> rewards{1.0F, 2.0F, 3.0F};
  const std::vector<float> values{0.5F, 1.0F, 2.0F};
  const std::vector<float> dones{0.0F, 1.0F, 0.0F};
  const std::vector<std::uint16_t> moves{2, 1, 3};
  const std::vector<float> bootstrap{4.0F};
  std::vector<float> adv(3), ret(3);
  compute_gae(rewards, values, dones, moves, bootstrap, 3, 1, GaeParams{0.5F, 0.5F}, adv, ret);
  // t=2: 3 moves, delta = 3 + 0.125*4 - 2 = 1.5;   A2 = 1.5
  // t=1: done, delta = 2 - 1 = 1;                  A1 = 1
  // t=0: 2 moves, delta = 1 + 0.25*1 - 0.5 = 0.75; A0 = 0.75 + 0.25*0.5 * 1 = 0.875
  EXPECT_FLOAT_EQ(adv[2], 1.5F);
  EXPECT_FLOAT_EQ(adv[1], 1.0F);
  EXPECT_FLOAT_EQ(adv[0], 0.875F);
  EXPECT_FLOAT_EQ(ret[0], 1.375F);
  // One move each is the same as no moves given.
  std::vector<float> adv1(3), ret1(3), adv0(3), ret0(3);
  compute_gae(rewards, values, dones, std::vector<std::uint16_t>{1, 1, 1}, bootstrap, 3, 1, GaeParams{0.5F, 0.5F}, adv1,
              ret1);
  compute_gae(rewards, values, dones, {}, bootstrap, 3, 1, GaeParams{0.5F, 0.5F}, adv0, ret0);
  EXPECT_EQ(adv1, adv0);
}

TEST(Gae, RejectsMismatchedSizes) {
  std::vector<float> a(3), b(3);
  EXPECT_THROW(compute_gae(a, a, a, {}, std::vector<float>(2), 3, 1, GaeParams{}, a, b), std::invalid_argument);
  EXPECT_EQ(testing::error_of<std::invalid_argument>([&] {
              compute_gae(a, a, a, std::vector<std::uint16_t>(2, 1), std::vector<float>(1), 3, 1, GaeParams{}, a, b);
            }),
            "compute_gae: spans do not match T=3 x N=1");
}

TEST(Gae, RejectsATransitionOfNoMoves) {
  std::vector<float> a(3), b(3);
  try {
    compute_gae(a, a, a, std::vector<std::uint16_t>{1, 0, 1}, std::vector<float>(1), 3, 1, GaeParams{}, a, b);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "compute_gae: transition 1 took 0 moves");
  }
}

}  // namespace
}  // namespace surveyor::rl
