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

// End-game starts: a hand-written teacher walks along the bottom row of a 40 x 6 room (the sensor's range
// is 20 cells, so the exposure rises as it goes); every episode begins where it first reached the drawn level.
VecEnvConfig endgame_config(double fraction) {
  VecEnvConfig c = small_config();
  c.env.max_steps = 60;
  c.env.target_exposure = 0.99;
  c.random_start = false;
  c.endgame.fraction = fraction;
  c.endgame.min_exposure = 0.7;
  c.endgame.max_exposure = 0.9;
  c.endgame.teacher = [](const Map& map) {
    sim::MappingEnv env(sim::EnvConfig{});
    env.reset(map, map.start);
    for (int a = 0; a < 8; ++a) {  // find the move that goes right (+x) from the start
      env.reset(map, map.start);
      (void)env.step(a);
      if (env.agent().x == map.start.x + 1 && env.agent().y == map.start.y)
        return std::vector<std::uint8_t>(38, static_cast<std::uint8_t>(a));
    }
    return std::vector<std::uint8_t>{};
  };
  return c;
}

TEST(VecEnv, EndgameStartsBeginWhereTheTeacherReachedTheLevelAndReportNoStats) {
  const std::vector<Map> maps{testing::empty_room(40, 6)};
  VecEnv env(endgame_config(1.0), maps);
  const VecEnvSnapshot snap = env.snapshot();
  for (int i = 0; i < env.num_envs(); ++i) {
    const sim::MappingEnv& e = env.env(i);
    EXPECT_TRUE(snap.envs[static_cast<std::size_t>(i)].endgame);
    EXPECT_FALSE(snap.envs[static_cast<std::size_t>(i)].actions.empty()) << "the start alone is below 0.7";
    EXPECT_EQ(e.steps(), static_cast<int>(snap.envs[static_cast<std::size_t>(i)].actions.size()));
    EXPECT_GE(e.exposure(), 0.7);
    EXPECT_LT(e.exposure(), 0.99);
    EXPECT_FALSE(e.done());
  }
  // Keep stepping (into the wall: -1 each) until every episode has ended at the step limit at least once.
  std::vector<int> actions(3, 0);
  std::vector<float> rewards(3), dones(3);
  std::vector<EpisodeStats> finished;
  int ended = 0;
  for (int t = 0; t < 200; ++t) {
    env.step(actions, rewards, dones, finished);
    for (const float d : dones) ended += d > 0.0F ? 1 : 0;
  }
  EXPECT_GT(ended, 3);
  EXPECT_TRUE(finished.empty()) << "end-game episodes must not count in the episode stats";
}

TEST(VecEnv, EndgameStartsAreDeterministicAndRestoreBitForBit) {
  const std::vector<Map> maps{testing::empty_room(40, 6), testing::empty_room(36, 5)};
  VecEnv a(endgame_config(0.5), maps);
  std::vector<int> actions(3);
  std::vector<float> rewards(3), dones(3), rewards_b(3), dones_b(3);
  std::vector<EpisodeStats> finished, finished_b;
  auto act = [&](int t) {
    for (int i = 0; i < 3; ++i) actions[static_cast<std::size_t>(i)] = (5 * t + i) % 8;
  };
  for (int t = 0; t < 90; ++t) {
    act(t);
    a.step(actions, rewards, dones, finished);
  }
  VecEnv b(endgame_config(0.5), maps);
  b.restore(a.snapshot());
  ASSERT_TRUE(std::equal(a.observations().begin(), a.observations().end(), b.observations().begin()));
  finished.clear();
  int endgame_episodes = 0;
  for (int t = 90; t < 300; ++t) {
    act(t);
    a.step(actions, rewards, dones, finished);
    b.step(actions, rewards_b, dones_b, finished_b);
    ASSERT_EQ(dones, dones_b) << "step " << t;
    ASSERT_TRUE(std::equal(a.observations().begin(), a.observations().end(), b.observations().begin())) << "step " << t;
    for (const auto& e : a.snapshot().envs) endgame_episodes += e.endgame ? 1 : 0;
  }
  EXPECT_EQ(finished.size(), finished_b.size());
  EXPECT_GT(endgame_episodes, 0);
  EXPECT_FALSE(finished.empty()) << "half the episodes are whole ones and report stats";
}

TEST(VecEnv, EndgameStartsNeedATeacherAndALevelBelowOne) {
  const std::vector<Map> maps{testing::empty_room(12, 10)};
  auto expect_error = [&](const VecEnvConfig& c, const std::string& needle) {
    try {
      const VecEnv env(c, maps);
      FAIL() << "accepted a config with " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  VecEnvConfig c = endgame_config(0.5);
  c.endgame.teacher = nullptr;
  expect_error(c, "endgame starts need a teacher");
  expect_error(endgame_config(1.5), "endgame fraction 1.5 is outside [0, 1]");
  c = endgame_config(0.5);
  c.endgame.max_exposure = 1.0;
  expect_error(c, "endgame exposures [0.7, 1]");
  c = endgame_config(1.0);
  c.endgame.teacher = [](const Map&) { return std::vector<std::uint8_t>{9}; };
  expect_error(c, "the endgame teacher's move 0 is 9");
}

}  // namespace
}  // namespace surveyor::rl
