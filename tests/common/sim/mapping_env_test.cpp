#include "common/sim/mapping_env.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "common/sim/observation.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::sim {
namespace {

constexpr int kUp = 0, kUpRight = 1, kRight = 2, kDownRight = 3, kDown = 4, kLeft = 6;

EnvConfig four_ray_config() {
  EnvConfig c;
  c.sensor = SensorConfig{4, 3};
  c.target_exposure = 1.0;
  c.collision_penalty = 2.5F;
  c.exposure_reward_scale = 0.5F;
  return c;
}

TEST(MappingEnv, CollisionIsNotExecutedAndIsPenalised) {
  const Map map = testing::map_from_ascii({"    ", " S# ", " .. ", "    "});
  MappingEnv env(four_ray_config());
  env.reset(map);
  const StepResult r = env.step(kRight);  // into the wall
  EXPECT_TRUE(r.collided);
  EXPECT_EQ(env.agent(), (Cell{1, 1}));
  EXPECT_FLOAT_EQ(r.reward, -1.0F - 2.5F);
  EXPECT_EQ(env.steps(), 1);
  // Diagonal past the wall corner (1,1) -> (2,2) between (2,1)=wall and (1,2)=free: refused.
  EXPECT_TRUE(env.step(kDownRight).collided);
  // Off the building into the outside ring: refused.
  EXPECT_TRUE(env.step(kUp).collided);
  EXPECT_FALSE(env.step(kDown).collided);
  EXPECT_EQ(env.agent(), (Cell{1, 2}));
}

TEST(MappingEnv, LinearExposureTermAddsToThePaperReward) {
  const Map map = testing::map_from_ascii({"        ", " S..... ", "        "});
  EnvConfig c = four_ray_config();
  c.exposure_reward_linear = 0.25F;
  MappingEnv env(c);
  env.reset(map);
  const StepResult r = env.step(kRight);  // one new cell, E = 5/6
  EXPECT_FLOAT_EQ(r.reward, static_cast<float>(-1.0 + 0.5 * 1 * (std::pow(5.0 / 6.0, 4) + 0.25)));
  EXPECT_FLOAT_EQ(env.step(kLeft).reward, -1.0F);  // nothing new: no exposure reward at all
  c.exposure_reward_linear = -0.1F;
  EXPECT_THROW(MappingEnv{c}, std::invalid_argument);
}

TEST(MappingEnv, RewardMatchesThePaperFormulaByHand) {
  // A 1-row corridor of 6 free cells, range-3 sensor with 4 rays.
  const Map map = testing::map_from_ascii({"        ", " S..... ", "        "});
  MappingEnv env(four_ray_config());
  const StepResult first = env.reset(map);
  // Start (1,1) + right ray (2,1) (3,1) (4,1) = 4 of 6 building cells.
  EXPECT_EQ(first.newly_exposed, 4);
  EXPECT_DOUBLE_EQ(env.exposure(), 4.0 / 6.0);
  const StepResult r = env.step(kRight);  // to (2,1): ray reaches (5,1): one new cell, E = 5/6
  EXPECT_EQ(r.newly_exposed, 1);
  const double e = 5.0 / 6.0;
  EXPECT_FLOAT_EQ(r.reward, static_cast<float>(-1.0 + 0.5 * 1 * std::pow(e, 4)));
  const StepResult last = env.step(kRight);  // to (3,1): (6,1) exposed, E = 1 -> success
  EXPECT_EQ(last.newly_exposed, 1);
  EXPECT_FLOAT_EQ(last.reward, static_cast<float>(-1.0 + 0.5));
  EXPECT_TRUE(last.done);
  EXPECT_TRUE(last.success);
  EXPECT_THROW(env.step(kRight), std::logic_error);
}

TEST(MappingEnv, IntegralRewardIsTheExposureIntegralUpToTheTarget) {
  const Map map = testing::map_from_ascii({"        ", " S..... ", "        "});
  EnvConfig c = four_ray_config();
  c.exposure_reward_linear = 0.25F;
  c.exposure_reward_integral = true;
  c.target_exposure = 0.9;
  const auto potential = [](double e) { return std::pow(e, 5) / 5.0 + 0.25 * e; };
  MappingEnv env(c);
  env.reset(map);                                         // E = 4/6
  EXPECT_FLOAT_EQ(env.step(kLeft).reward, -1.0F - 2.5F);  // the collision and step terms are the paper's
  const StepResult r = env.step(kRight);                  // E = 5/6
  EXPECT_FLOAT_EQ(r.reward, static_cast<float>(-1.0 + 0.5 * 6 * (potential(5.0 / 6.0) - potential(4.0 / 6.0))));
  // E = 1 passes the target 0.9: the cells beyond it earn nothing.
  const StepResult last = env.step(kRight);
  EXPECT_TRUE(last.success);
  EXPECT_FLOAT_EQ(last.reward, static_cast<float>(-1.0 + 0.5 * 6 * (potential(0.9) - potential(5.0 / 6.0))));
}

// The point of the integral form: every successful episode earns the same exposure reward, whatever order the
// cells came in, so the return is a constant minus the steps and the collision penalties. The per-cell sum of
// the paper's form depends on the order (it pays E after the step for a whole chunk).
TEST(MappingEnv, IntegralRewardSumsToAConstantMinusTheStepsOnEveryPath) {
  const Map map = testing::empty_room(30, 20);
  EnvConfig c;
  c.max_steps = 5000;
  c.target_exposure = 0.95;
  c.exposure_reward_scale = 10.0F;
  c.exposure_reward_linear = 0.1F;
  std::vector<double> per_cell_totals;
  for (const bool integral : {true, false}) {
    c.exposure_reward_integral = integral;
    for (const unsigned seed : {1U, 2U, 3U}) {
      MappingEnv env(c);
      env.reset(map);
      const double start_exposure = env.exposure();
      std::mt19937 rng(seed);
      double total = 0.0;
      int collisions = 0;
      while (!env.done()) {
        const StepResult r = env.step(static_cast<int>(rng() % 8));
        total += r.reward;
        collisions += r.collided ? 1 : 0;
      }
      ASSERT_TRUE(env.knowledge().exposure() >= c.target_exposure) << "seed " << seed;
      const double exposure_reward = total + env.steps() + static_cast<double>(c.collision_penalty) * collisions;
      if (integral) {
        const auto potential = [](double e) { return std::pow(e, 5) / 5.0 + 0.1 * e; };
        const int n = env.knowledge().building_cells();
        EXPECT_NEAR(exposure_reward, 10.0 * n * (potential(0.95) - potential(start_exposure)), 0.05) << "seed " << seed;
      } else {
        per_cell_totals.push_back(exposure_reward);
      }
    }
  }
  EXPECT_NE(per_cell_totals[0], per_cell_totals[1]);
  EXPECT_NE(per_cell_totals[1], per_cell_totals[2]);
}

TEST(MappingEnv, EndsAtTheStepLimitWithoutSuccess) {
  const Map map = testing::map_from_ascii({"       ", " S#... ", "       "});
  EnvConfig c = four_ray_config();
  c.max_steps = 3;
  MappingEnv env(c);
  env.reset(map);
  StepResult r;
  for (int i = 0; i < 3; ++i) r = env.step(kLeft);
  EXPECT_TRUE(r.done);
  EXPECT_FALSE(r.success);
}

TEST(MappingEnv, SameMapAndActionsGiveIdenticalStates) {
  const Map map = testing::empty_room(30, 20);
  std::mt19937 rng(7);
  std::vector<int> actions(300);
  for (int& a : actions) a = static_cast<int>(rng() % 8);
  auto run = [&] {
    EnvConfig c;
    c.max_steps = 1000;
    MappingEnv env(c);
    env.reset(map);
    std::vector<std::uint8_t> trace;
    ObservationConfig oc{64, 32, Pooling::kMax};
    std::vector<std::uint8_t> obs(static_cast<std::size_t>(oc.pixels()));
    std::vector<std::uint8_t> scratch(64 * 64);
    std::vector<float> rewards;
    for (const int a : actions) {
      if (env.done()) break;
      rewards.push_back(env.step(a).reward);
      encode_observation(env.knowledge(), env.agent(), oc, obs, scratch);
      trace.insert(trace.end(), obs.begin(), obs.end());
    }
    return std::make_pair(trace, rewards);
  };
  EXPECT_EQ(run(), run());
}

TEST(MappingEnv, RejectsBadConfigAndStart) {
  EnvConfig c;
  c.target_exposure = 0.0;
  EXPECT_THROW(MappingEnv{c}, std::invalid_argument);
  c.target_exposure = 1.5;
  EXPECT_THROW(MappingEnv{c}, std::invalid_argument);
  MappingEnv env(EnvConfig{});
  const Map map = testing::map_from_ascii({"    ", " S# ", "    "});
  const Map room = testing::empty_room(30, 30);
  EXPECT_THROW(env.reset(map, Cell{2, 1}), std::invalid_argument);
  EXPECT_THROW(env.reset(map, Cell{9, 9}), std::invalid_argument);
  env.reset(room);
  EXPECT_THROW(env.step(8), std::invalid_argument);
  (void)kUpRight;
}

}  // namespace
}  // namespace surveyor::sim
