#include "common/sim/observation.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "common/sim/mapping_env.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::sim {
namespace {

TEST(Observation, AgentAtCentreAndOutsideFilledWithObstacle) {
  const Map map = testing::map_from_ascii({"     ", " S.. ", " ... ", "     "});
  EnvConfig c;
  c.target_exposure = 1.0;
  MappingEnv env(c);
  env.reset(map);
  const ObservationConfig oc{8, 8, Pooling::kMax};
  std::vector<std::uint8_t> obs(64);
  encode_observation(env.knowledge(), env.agent(), oc, obs, {});
  // Agent (1,1) sits at pixel (4,4); pixel (px,py) shows cell (px - 3, py - 3).
  EXPECT_EQ(obs[4 * 8 + 4], kAgentValue);
  EXPECT_EQ(obs[4 * 8 + 5], kFreeValue);       // cell (2,1)
  EXPECT_EQ(obs[4 * 8 + 3], kObstacleValue);   // cell (0,1): outside the building
  EXPECT_EQ(obs[0], kObstacleValue);           // cell (-3,-3): off the grid
  EXPECT_EQ(obs[7 * 8 + 7], kObstacleValue);   // cell (4,4): off the grid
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

}  // namespace
}  // namespace surveyor::sim
