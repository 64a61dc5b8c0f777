#include "common/rl/vec_env.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "tests/support/test_maps.hpp"

namespace surveyor::rl {
namespace {

VecEnvConfig small_config() {
  VecEnvConfig c;
  c.num_envs = 3;
  c.observation = sim::ObservationConfig{32, 16, sim::Pooling::kMax};
  c.env.max_steps = 20;
  c.seed = 5;
  return c;
}

std::vector<std::uint8_t> run(const std::vector<Map>& maps, int steps, std::vector<EpisodeStats>& finished) {
  VecEnv env(small_config(), maps);
  std::vector<int> actions(3);
  std::vector<float> rewards(3), dones(3);
  std::vector<std::uint8_t> trace;
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < 3; ++i) actions[static_cast<std::size_t>(i)] = (t + i) % 8;
    env.step(actions, rewards, dones, finished);
    trace.insert(trace.end(), env.observations().begin(), env.observations().end());
  }
  return trace;
}

TEST(VecEnv, ResetsFinishedEpisodesAndReportsThem) {
  const std::vector<Map> maps{testing::empty_room(12, 10), testing::empty_room(15, 9)};
  std::vector<EpisodeStats> finished;
  (void)run(maps, 45, finished);
  ASSERT_FALSE(finished.empty());
  for (const auto& e : finished) {
    EXPECT_GE(e.length, 1);
    EXPECT_LE(e.length, 20);
    EXPECT_TRUE(e.success || e.length == 20);
  }
}

TEST(VecEnv, SameSeedSameTrajectory) {
  const std::vector<Map> maps{testing::empty_room(12, 10), testing::empty_room(15, 9)};
  std::vector<EpisodeStats> a, b;
  EXPECT_EQ(run(maps, 30, a), run(maps, 30, b));
  EXPECT_EQ(a.size(), b.size());
}

TEST(VecEnv, RejectsEmptyMapListAndBadSpans) {
  const std::vector<Map> none;
  EXPECT_THROW(VecEnv(small_config(), none), std::invalid_argument);
  const std::vector<Map> maps{testing::empty_room(12, 10)};
  VecEnv env(small_config(), maps);
  std::vector<int> actions(2);
  std::vector<float> r(3), d(3);
  std::vector<EpisodeStats> f;
  EXPECT_THROW(env.step(actions, r, d, f), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::rl
