#include "common/sim/observation.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "common/sim/mapping_env.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::sim {
namespace {

// An episode that never ends at a target, so the observation can be inspected after any move.
EnvConfig never_done() {
  EnvConfig c;
  c.target_exposure = 1.0;
  return c;
}

TEST(Observation, AgentAtCentreAndOutsideFilledWithObstacle) {
  const Map map = testing::map_from_ascii({"     ", " S.. ", " ... ", "     "});
  MappingEnv env(never_done());
  env.reset(map);
  const ObservationConfig oc{8, 8, Pooling::kMax};
  std::vector<std::uint8_t> obs(64);
  encode_observation(env.knowledge(), env.agent(), oc, obs, {});
  // Agent (1,1) sits at pixel (4,4); pixel (px,py) shows cell (px - 3, py - 3).
  EXPECT_EQ(obs[4 * 8 + 4], kAgentValue);
  EXPECT_EQ(obs[4 * 8 + 5], kFreeValue);      // cell (2,1)
  EXPECT_EQ(obs[4 * 8 + 3], kObstacleValue);  // cell (0,1): outside the building
  EXPECT_EQ(obs[0], kObstacleValue);          // cell (-3,-3): off the grid
  EXPECT_EQ(obs[7 * 8 + 7], kObstacleValue);  // cell (4,4): off the grid
}

TEST(Observation, MaxPoolingKeepsThePalette) {
  const Map map = testing::empty_room(10, 10);
  MappingEnv env(EnvConfig{});
  env.reset(map);
  const ObservationConfig oc{32, 8, Pooling::kMax};
  std::vector<std::uint8_t> obs(64);
  std::vector<std::uint8_t> scratch(32 * 32);
  encode_observation(env.knowledge(), env.agent(), oc, obs, scratch);
  for (const std::uint8_t v : obs) {
    EXPECT_TRUE(v == kFreeValue || v == kUnknownValue || v == kObstacleValue || v == kAgentValue) << int{v};
  }
  EXPECT_EQ(obs[4 * 8 + 4], kAgentValue);
}

TEST(Observation, RejectsSizesThatDoNotDivide) {
  EXPECT_THROW(validate_observation_config(ObservationConfig{128, 60, Pooling::kMax}), std::invalid_argument);
  EXPECT_THROW(validate_observation_config(ObservationConfig{7, 7, Pooling::kMax}), std::invalid_argument);
  EXPECT_NO_THROW(validate_observation_config(ObservationConfig{128, 64, Pooling::kMean}));
  EXPECT_THROW((void)parse_pooling("min"), std::invalid_argument);
}

// The vectorised 2x max pool must agree with the block maximum computed naively.
TEST(Observation, TwoByTwoMaxPoolEqualsNaiveBlockMaximum) {
  const Map map = testing::map_from_ascii({"        ", " S..#.. ", " .#.... ", " ...#.. ", "        "});
  MappingEnv env(never_done());
  env.reset(map);
  std::vector<std::uint8_t> full(16 * 16), pooled(8 * 8), scratch(16 * 16);
  encode_observation(env.knowledge(), env.agent(), ObservationConfig{16, 16, Pooling::kMax}, full, {});
  encode_observation(env.knowledge(), env.agent(), ObservationConfig{16, 8, Pooling::kMax}, pooled, scratch);
  full[8 * 16 + 8] = env.knowledge().at(env.agent().x, env.agent().y);  // undo the agent mark before pooling
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      std::uint8_t m = 0;
      for (int d = 0; d < 4; ++d) m = std::max(m, full[static_cast<std::size_t>((2 * y + d / 2) * 16 + 2 * x + d % 2)]);
      if (x == 4 && y == 4) m = kAgentValue;
      EXPECT_EQ(pooled[static_cast<std::size_t>(y * 8 + x)], m) << x << "," << y;
    }
  }
}

// The two-channel image interleaves, per pixel, the local crop and the pooled global crop, each exactly as
// the one-channel encoding of that crop would give it.
TEST(Observation, GlobalChannelInterleavesTheLocalAndThePooledWideView) {
  const Map map = testing::map_from_ascii({"          ", " S..#...  ", " .#....#. ", " ...#.... ", "          "});
  MappingEnv env(never_done());
  env.reset(map);
  const ObservationConfig local{8, 8, Pooling::kMax};
  const ObservationConfig wide{32, 8, Pooling::kMean};
  ObservationConfig both = local;
  both.global_window = 32;
  both.global_pooling = Pooling::kMean;
  ASSERT_EQ(both.channels(), 2);
  ASSERT_EQ(both.bytes(), 128);
  std::vector<std::uint8_t> a(64), b(64), ab(128), scratch(both.scratch_bytes());
  encode_observation(env.knowledge(), env.agent(), local, a, scratch);
  encode_observation(env.knowledge(), env.agent(), wide, b, scratch);
  encode_observation(env.knowledge(), env.agent(), both, ab, scratch);
  for (std::size_t p = 0; p < 64; ++p) {
    EXPECT_EQ(ab[2 * p], a[p]) << p;
    EXPECT_EQ(ab[2 * p + 1], b[p]) << p;
  }
  EXPECT_EQ(ab[2 * (4 * 8 + 4) + 1], kAgentValue);
  // Mean pooling of a block half free, half unknown gives a grey between the two.
  bool grey = false;
  for (std::size_t p = 0; p < 64; ++p)
    grey = grey || (b[p] != kFreeValue && b[p] != kUnknownValue && b[p] != kObstacleValue && b[p] != kAgentValue);
  EXPECT_TRUE(grey);
}

TEST(Observation, RejectsABadGlobalWindowAndAShortScratch) {
  ObservationConfig oc{64, 64, Pooling::kMax};
  oc.global_window = 96;  // not a multiple of 64
  EXPECT_THROW(validate_observation_config(oc), std::invalid_argument);
  oc.global_window = 32;  // smaller than the output
  EXPECT_THROW(validate_observation_config(oc), std::invalid_argument);
  oc.global_window = 128;
  EXPECT_NO_THROW(validate_observation_config(oc));
  const Map map = testing::empty_room(10, 10);
  MappingEnv env(EnvConfig{});
  env.reset(map);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(oc.bytes())), scratch(128 * 128);  // planes missing
  EXPECT_THROW(encode_observation(env.knowledge(), env.agent(), oc, out, scratch), std::invalid_argument);
}

// Goal channels: after the map channels, one per path, the path's cells at the wall value and its goal at
// twice that, in the widest view's geometry (here the 32-cell global crop pooled 4x: 4 cells per pixel).
TEST(Observation, GoalChannelsDrawEachPathInItsOwnChannel) {
  const Map map = testing::map_from_ascii({"          ", " S..#...  ", " .#....#. ", " ...#.... ", "          "});
  MappingEnv env(never_done());
  env.reset(map);
  ObservationConfig both{8, 8, Pooling::kMax};
  both.global_window = 32;
  ObservationConfig goals = both;
  goals.goal_channels = 3;
  ASSERT_EQ(goals.channels(), 5);
  std::vector<std::uint8_t> maps_only(static_cast<std::size_t>(both.bytes())),
      image(static_cast<std::size_t>(goals.bytes()));
  std::vector<std::uint8_t> scratch(goals.scratch_bytes());
  encode_observation(env.knowledge(), env.agent(), both, maps_only, scratch);
  const int w = map.width;
  // Agent at (1, 1): the global crop's top-left cell is (-15, -15), so cell (x, y) is pixel ((x + 15) / 4, (y + 15) /
  // 4).
  const std::vector<std::vector<int>> paths{{1 * w + 2, 1 * w + 3}, {2 * w + 1, 3 * w + 1, 3 * w + 2}};
  encode_observation(env.knowledge(), env.agent(), goals, image, scratch, paths);
  auto at = [&](int px, int py, int channel) { return image[static_cast<std::size_t>((py * 8 + px) * 5 + channel)]; };
  for (int p = 0; p < 64; ++p) {  // the map channels are those of the image without goals
    EXPECT_EQ(image[static_cast<std::size_t>(5 * p)], maps_only[static_cast<std::size_t>(2 * p)]) << p;
    EXPECT_EQ(image[static_cast<std::size_t>(5 * p + 1)], maps_only[static_cast<std::size_t>(2 * p + 1)]) << p;
  }
  // Path 0 ends at (3, 1): pixel (4, 4), which also holds its first cell (2, 1): the goal value wins.
  EXPECT_EQ(at(4, 4, 2), 2 * kObstacleValue);
  // Path 1: (1, 2) and (1, 3) are pixel (4, 4) with the goal (2, 3) there too.
  EXPECT_EQ(at(4, 4, 3), 2 * kObstacleValue);
  EXPECT_EQ(at(4, 4, 4), 0);  // no third path: the channel stays empty
  int lit = 0;
  for (int p = 0; p < 64; ++p) lit += image[static_cast<std::size_t>(5 * p + 2)] != 0 ? 1 : 0;
  EXPECT_EQ(lit, 1);
  // A path cell away from its goal is drawn at the wall value: (2, 1) seen in an 8-cell crop with no pooling.
  ObservationConfig fine{8, 8, Pooling::kMax};
  fine.goal_channels = 1;
  std::vector<std::uint8_t> small(static_cast<std::size_t>(fine.bytes())), small_scratch(fine.scratch_bytes());
  const std::vector<std::vector<int>> one{{1 * w + 2, 1 * w + 3}};
  encode_observation(env.knowledge(), env.agent(), fine, small, small_scratch, one);
  EXPECT_EQ(small[static_cast<std::size_t>((4 * 8 + 5) * 2 + 1)], kObstacleValue);      // cell (2, 1): pixel (5, 4)
  EXPECT_EQ(small[static_cast<std::size_t>((4 * 8 + 6) * 2 + 1)], 2 * kObstacleValue);  // the goal (3, 1)
  EXPECT_EQ(small[static_cast<std::size_t>((4 * 8 + 4) * 2)], kAgentValue);
  // More paths than goal channels, and a goal channel count out of range, are refused.
  const std::vector<std::vector<int>> two{{1 * w + 2}, {1 * w + 3}};
  using testing::error_of;
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              encode_observation(env.knowledge(), env.agent(), fine, small, small_scratch, two);
            }).find("2 goal paths for 1 goal channels"),
            std::string::npos);
  fine.goal_channels = 9;
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              validate_observation_config(fine);
            }).find("goal_channels = 9 must be in 0..8"),
            std::string::npos);
  fine.goal_channels = -1;
  EXPECT_NE(error_of<std::invalid_argument>([&] {
              validate_observation_config(fine);
            }).find("goal_channels = -1 must be in 0..8"),
            std::string::npos);
}

}  // namespace
}  // namespace surveyor::sim
