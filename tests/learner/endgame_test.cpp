// End-game starts with the real teacher: the frontier planner's moves on d1 buildings, and the PPO config
// fields that switch them on.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/maps/generate.hpp"
#include "common/rl/vec_env.hpp"
#include "learner/ppo_config.hpp"
#include "tests/learner/ppo_test_support.hpp"

namespace surveyor::learner {
namespace {

// Tuning-seed d1 buildings (generate_map_set: maps 0 .. n-1 of the seed).
std::vector<Map> d1_maps(int n) { return maps::generate_map_set(maps::MapKind::kD1, n, 100).maps; }

TEST(EndgameStarts, TheFrontierTeacherFinishesTheEpisode) {
  const Map map = d1_maps(1).front();
  PpoConfig c;
  const rl::VecEnvConfig v = vec_env_config(c, 1, 0);
  const std::vector<std::uint8_t> moves = frontier_moves(map, v.env, hint_planner_config(c));
  sim::MappingEnv env(v.env);
  env.reset(map, map.start);
  for (const std::uint8_t a : moves) {
    ASSERT_FALSE(env.done());
    EXPECT_FALSE(env.step(a).collided);
  }
  EXPECT_TRUE(env.done());
  EXPECT_GT(moves.size(), 100U);  // a d1 building takes the planner ~300 moves to 98%
}

TEST(EndgameStarts, EpisodesBeginBetweenTheLevelsAndBelowTheTarget) {
  const std::vector<Map> maps = d1_maps(2);
  PpoConfig c;
  c.endgame_fraction = 1.0;
  c.endgame_min_exposure = 0.8;
  c.endgame_max_exposure = 0.95;
  validate(c);
  const rl::VecEnv envs(vec_env_config(c, 4, 3), maps);
  for (int i = 0; i < envs.num_envs(); ++i) {
    EXPECT_GE(envs.env(i).exposure(), 0.8);
    EXPECT_LT(envs.env(i).exposure(), c.target_exposure);
    EXPECT_GT(envs.env(i).steps(), 50);
  }
}

TEST(EndgameStarts, ConfigNamesTheBadField) {
  auto message = [](const PpoConfig& c) { return testing::validation_message(c); };
  PpoConfig c;
  c.endgame_fraction = 1.5;
  EXPECT_NE(message(c).find("'endgame_fraction' = 1.5"), std::string::npos) << message(c);
  c.endgame_fraction = 0.3;
  c.endgame_max_exposure = 0.98;  // = target_exposure
  EXPECT_NE(message(c).find("'endgame_max_exposure'"), std::string::npos) << message(c);
  c.endgame_max_exposure = 0.9;
  c.endgame_min_exposure = 0.95;
  EXPECT_NE(message(c).find("'endgame_min_exposure'"), std::string::npos) << message(c);
}

}  // namespace
}  // namespace surveyor::learner
