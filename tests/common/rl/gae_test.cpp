#include "common/rl/gae.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace surveyor::rl {
namespace {

TEST(Gae, MatchesHandComputedValues) {
  // T = 3, N = 1, gamma = 0.5, lambda = 0.5; episode ends after step 1 (index 1).
  const std::vector<float> rewards{1.0F, 2.0F, 3.0F};
  const std::vector<float> values{0.5F, 1.0F, 2.0F};
  const std::vector<float> dones{0.0F, 1.0F, 0.0F};
  const std::vector<float> bootstrap{4.0F};
  std::vector<float> adv(3), ret(3);
  compute_gae(rewards, values, dones, bootstrap, 3, 1, GaeParams{0.5F, 0.5F}, adv, ret);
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
  compute_gae(rewards, values, dones, bootstrap, 2, 2, GaeParams{1.0F, 1.0F}, adv, ret);
  EXPECT_FLOAT_EQ(adv[0], 2.0F);
  EXPECT_FLOAT_EQ(adv[2], 1.0F);
  EXPECT_FLOAT_EQ(adv[1], 0.0F);
  EXPECT_FLOAT_EQ(adv[3], 0.0F);
}

TEST(Gae, RejectsMismatchedSizes) {
  std::vector<float> a(3), b(3);
  EXPECT_THROW(compute_gae(a, a, a, std::vector<float>(2), 3, 1, GaeParams{}, a, b), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::rl
