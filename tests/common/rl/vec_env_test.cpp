#include "common/rl/vec_env.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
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

// A snapshot taken mid-episode and restored into a fresh VecEnv continues exactly as the original.
TEST(VecEnv, SnapshotRestoreContinuesBitForBit) {
  const std::vector<Map> maps{testing::empty_room(12, 10), testing::empty_room(15, 9)};
  std::vector<int> actions(3);
  std::vector<float> rewards(3), dones(3), rewards_b(3), dones_b(3);
  std::vector<EpisodeStats> finished, finished_b;
  auto act = [&](int t) {
    for (int i = 0; i < 3; ++i) actions[static_cast<std::size_t>(i)] = (3 * t + i) % 8;
  };
  VecEnv a(small_config(), maps);
  for (int t = 0; t < 27; ++t) {
    act(t);
    a.step(actions, rewards, dones, finished);
  }
  const VecEnvSnapshot snap = a.snapshot();
  VecEnv b(small_config(), maps);
  b.restore(snap);
  ASSERT_TRUE(std::equal(a.observations().begin(), a.observations().end(), b.observations().begin()));
  finished.clear();
  for (int t = 27; t < 70; ++t) {
    act(t);
    a.step(actions, rewards, dones, finished);
    b.step(actions, rewards_b, dones_b, finished_b);
    ASSERT_EQ(rewards, rewards_b) << "step " << t;
    ASSERT_EQ(dones, dones_b) << "step " << t;
    ASSERT_TRUE(std::equal(a.observations().begin(), a.observations().end(), b.observations().begin())) << "step " << t;
  }
  ASSERT_EQ(finished.size(), finished_b.size());
  for (std::size_t i = 0; i < finished.size(); ++i) {
    EXPECT_EQ(finished[i].episode_return, finished_b[i].episode_return);  // returns include the replayed part
    EXPECT_EQ(finished[i].length, finished_b[i].length);
  }
}

TEST(VecEnv, RestoreNamesWhatDoesNotFit) {
  const std::vector<Map> maps{testing::empty_room(12, 10)};
  VecEnv env(small_config(), maps);
  auto expect_error = [&](const VecEnvSnapshot& s, const std::string& needle) {
    try {
      env.restore(s);
      FAIL() << "accepted a snapshot with " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const VecEnvSnapshot good = env.snapshot();
  VecEnvSnapshot s = good;
  s.envs.pop_back();
  expect_error(s, "snapshot has 2 envs");
  s = good;
  s.envs[1].map_index = 4;
  expect_error(s, "env 1 map_index 4");
  s = good;
  s.envs[2].start_cell = 0;  // the outer wall
  expect_error(s, "env 2 start_cell 0");
  s = good;
  s.envs[0].actions = {1, 9};
  expect_error(s, "env 0 action 1 is 9");
  s = good;
  s.envs[0].actions.assign(25, 0);  // longer than the 20-step limit
  expect_error(s, "env 0 episode ended before action");
}

}  // namespace
}  // namespace surveyor::rl
