#include "common/planning/frontier_planner.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/sim/mapping_env.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::planning {
namespace {

// A building of 3 x 3 rooms separated by 1-cell walls with a 2-cell door in each internal wall, with
// door positions drawn from `seed`.
Map rooms_map(unsigned seed) {
  std::mt19937 rng(seed);
  const int room = 9;
  const int side = 3 * room + 2;  // inner walls at room, 2*room+1
  std::vector<std::string> rows(static_cast<std::size_t>(side + 2),
                                std::string(static_cast<std::size_t>(side + 2), ' '));
  for (int y = 1; y <= side; ++y) {
    for (int x = 1; x <= side; ++x) {
      const bool wall_x = (x - 1) % (room + 1) == room;
      const bool wall_y = (y - 1) % (room + 1) == room;
      rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = (wall_x || wall_y) ? '#' : '.';
    }
  }
  auto door = [&](int x, int y, bool vertical_wall) {
    const int o = static_cast<int>(rng() % static_cast<unsigned>(room - 2));
    for (int k = 0; k < 2; ++k) {
      if (vertical_wall) rows[static_cast<std::size_t>(y + o + k)][static_cast<std::size_t>(x)] = '.';
      else rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x + o + k)] = '.';
    }
  };
  for (int ry = 0; ry < 3; ++ry) {
    for (int rx = 0; rx < 3; ++rx) {
      const int x0 = 1 + rx * (room + 1);
      const int y0 = 1 + ry * (room + 1);
      if (rx < 2) door(x0 + room, y0, true);
      if (ry < 2) door(x0, y0 + room, false);
    }
  }
  rows[2][2] = 'S';
  return testing::map_from_ascii(rows, "rooms");
}

struct Episode {
  int steps = 0;
  bool success = false;
  int collisions = 0;
};

Episode run(FrontierPlanner& planner, const Map& map, double target) {
  sim::EnvConfig c;
  c.target_exposure = target;
  sim::MappingEnv env(c);
  sim::StepResult r = env.reset(map);
  planner.reset();
  Episode e;
  while (!r.done) {
    const auto action = planner.act(PlannerInput{env.knowledge(), env.agent(), env.rays()});
    if (!action) break;
    r = env.step(*action);
    e.collisions += r.collided ? 1 : 0;
  }
  e.steps = env.steps();
  e.success = r.success;
  return e;
}

FrontierConfig tour_config(int cluster_size, int min_gain) {
  FrontierConfig c;
  c.tour_cluster_size = cluster_size;
  c.tour_min_gain = min_gain;
  return c;
}

TEST(FrontierPlanner, NeverCollidesAndAlwaysFinishesOnReachableMaps) {
  std::vector<FrontierConfig> configs{FrontierConfig{FrontierMode::kNearest, CostUtilityForm::kExp, 0.3},
                                      FrontierConfig{FrontierMode::kCostUtility, CostUtilityForm::kExp, 0.3},
                                      tour_config(1, 1), tour_config(8, 1), tour_config(16, 12)};
  for (const FrontierConfig& config : configs) {
    for (unsigned seed = 0; seed < 6; ++seed) {
      const Map map = rooms_map(seed);
      ASSERT_TRUE(all_free_cells_reachable(map));
      FrontierPlanner planner(config);
      // 100% too for the cost-utility configs (next-best-view candidates see inside wall corners that no
      // frontier cell borders, so nearest frontier can stop short of 100%).
      for (const double target : {0.98, 1.0}) {
        if (target == 1.0 && config.mode == FrontierMode::kNearest) continue;
        const Episode e = run(planner, map, target);
        EXPECT_TRUE(e.success) << planner.name() << " seed " << seed << " target " << target;
        EXPECT_EQ(e.collisions, 0) << planner.name() << " seed " << seed;
        EXPECT_LE(e.steps, 400);
      }
    }
  }
}

TEST(FrontierPlanner, RejectsBadConfig) {
  FrontierConfig c;
  c.lambda = -1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.tour_cluster_size = -1;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.tour_min_gain = 0;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
  c = FrontierConfig{};
  c.path_gain_top_k = -2;
  EXPECT_THROW(FrontierPlanner{c}, std::invalid_argument);
}

TEST(DistanceField, MultiSourceGivesTheDistanceToTheNearestSource) {
  const Map map = testing::empty_room(9, 1);  // free cells (1..9, 1)
  sim::EnvConfig c;
  c.target_exposure = 1.0;
  sim::MappingEnv env(c);
  env.reset(map);  // range 20: the whole corridor is known
  DistanceField f;
  f.compute_multi(env.knowledge(), {map.index(2, 1), map.index(8, 1), map.index(2, 1)});
  EXPECT_EQ(f.distance(map.index(1, 1)), 1);
  EXPECT_EQ(f.distance(map.index(2, 1)), 0);
  EXPECT_EQ(f.distance(map.index(5, 1)), 3);
  EXPECT_EQ(f.distance(map.index(6, 1)), 2);
  EXPECT_EQ(f.distance(map.index(9, 1)), 1);
  EXPECT_EQ(f.order().size(), 9U);
  EXPECT_THROW(f.compute_multi(env.knowledge(), {}), std::logic_error);
}

TEST(FrontierPlanner, GivesUpOnlyWhenNothingReachableIsUnknown) {
  // The right room is sealed off: after the left room is mapped no frontier is reachable.
  const Map map = testing::map_from_ascii({"        ", " S.#... ", " ..#... ", "        "});
  FrontierPlanner planner(FrontierConfig{});
  const Episode e = run(planner, map, 1.0);
  EXPECT_FALSE(e.success);
  EXPECT_LT(e.steps, 10);
}

TEST(FrontierPlanner, UtilityCountsUnknownCellsOnceTreatingUnknownAsOpen) {
  const Map map = testing::empty_room(5, 1);  // a 5-cell corridor
  sim::EnvConfig c;
  c.sensor = sim::SensorConfig{4, 2};
  c.target_exposure = 1.0;
  sim::MappingEnv env(c);
  env.reset(map);  // start (1,1) sees (2,1) (3,1); (4,1) (5,1) unknown
  FrontierPlanner planner(FrontierConfig{});
  const PlannerInput in{env.knowledge(), env.agent(), env.rays()};
  EXPECT_EQ(planner.utility(in, map.index(3, 1)), 2);  // right ray from (3,1): (4,1) and (5,1)
  EXPECT_EQ(planner.utility(in, map.index(2, 1)), 1);  // range 2: reaches (4,1) only
}

TEST(FrontierPlanner, CostUtilityBeatsNearestOnRoomMaps) {
  int nearest = 0;
  int cost_utility = 0;
  for (unsigned seed = 0; seed < 6; ++seed) {
    const Map map = rooms_map(seed);
    FrontierPlanner n(FrontierConfig{FrontierMode::kNearest, CostUtilityForm::kLinear, 0.0});
    FrontierPlanner u(FrontierConfig{FrontierMode::kCostUtility, CostUtilityForm::kExp, 0.3});
    nearest += run(n, map, 0.98).steps;
    cost_utility += run(u, map, 0.98).steps;
  }
  EXPECT_LT(cost_utility, nearest);
}

}  // namespace
}  // namespace surveyor::planning
