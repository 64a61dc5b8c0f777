#include "common/sim/sensor.hpp"

#include <gtest/gtest.h>

#include <set>
#include <utility>
#include <vector>

#include "common/sim/mapping_env.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::sim {
namespace {

std::vector<std::pair<int, int>> ray_cells(const RayTable& t, int r) {
  std::vector<std::pair<int, int>> cells;
  for (const CellOffset* o = t.ray_begin(r); o != t.ray_end(r); ++o) cells.emplace_back(o->dx, o->dy);
  return cells;
}

TEST(RayTable, AxisRayCrossesRangeCells) {
  const RayTable t(SensorConfig{16, 20});
  ASSERT_EQ(t.num_rays(), 16);
  const auto right = ray_cells(t, 0);
  ASSERT_EQ(right.size(), 20U);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(right[static_cast<std::size_t>(k)], std::make_pair(k + 1, 0));
  const auto up = ray_cells(t, 4);  // 90 degrees counter-clockwise on screen is -y
  ASSERT_EQ(up.size(), 20U);
  EXPECT_EQ(up.front(), std::make_pair(0, -1));
}

TEST(RayTable, DiagonalRayGoesThroughCornersIntoDiagonalCells) {
  const RayTable t(SensorConfig{16, 20});
  const auto up_right = ray_cells(t, 2);  // 45 degrees
  // Diagonal cell k is entered at (k - 0.5) * sqrt(2) <= 20  =>  k <= 14.
  ASSERT_EQ(up_right.size(), 14U);
  for (int k = 0; k < 14; ++k) EXPECT_EQ(up_right[static_cast<std::size_t>(k)], std::make_pair(k + 1, -(k + 1)));
}

TEST(RayTable, ShallowRayCrossesTheCellsOfItsLine) {
  // 22.5 degrees: slope tan(22.5) = 0.414; the segment from (0.5, 0.5) crosses y boundaries at
  // x = 0.5 + 0.5 / 0.414 = 1.707 and 0.5 + 1.5 / 0.414 = 4.12.
  const RayTable t(SensorConfig{16, 20});
  const auto r = ray_cells(t, 1);
  ASSERT_GE(r.size(), 5U);
  EXPECT_EQ(r[0], std::make_pair(1, 0));
  EXPECT_EQ(r[1], std::make_pair(1, -1));
  EXPECT_EQ(r[2], std::make_pair(2, -1));
  EXPECT_EQ(r[3], std::make_pair(3, -1));
  EXPECT_EQ(r[4], std::make_pair(4, -1));
  EXPECT_EQ(r[5], std::make_pair(4, -2));
}

TEST(RayTable, RejectsBadConfig) {
  EXPECT_THROW(RayTable(SensorConfig{0, 20}), std::invalid_argument);
  EXPECT_THROW(RayTable(SensorConfig{16, 0}), std::invalid_argument);
}

TEST(Sensor, ExposesExactlyTheCellsUpToAndIncludingTheFirstObstacle) {
  // 4 rays (right, up, left, down), range 3, on a hand-drawn map.
  const Map map = testing::map_from_ascii({
      "       ",
      " ..... ",
      " .#... ",
      " .S..# ",
      " ..... ",
      "       ",
  });
  EnvConfig config;
  config.sensor = SensorConfig{4, 3};
  config.target_exposure = 1.0;
  MappingEnv env(config);
  env.reset(map);
  std::set<std::pair<int, int>> known;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      if (map.is_building(x, y) && env.knowledge().at(x, y) != kUnknownValue) known.emplace(x, y);
    }
  }
  // Agent (2,3). Right: (3,3) (4,3) (5,3)=wall. Up: (2,2)=wall stops. Left: (1,3) then grid ring (0,3)
  // is outside the building (already known). Down: (2,4) then the ring.
  const std::set<std::pair<int, int>> expected{{2, 3}, {3, 3}, {4, 3}, {5, 3}, {2, 2}, {1, 3}, {2, 4}};
  EXPECT_EQ(known, expected);
  EXPECT_EQ(env.knowledge().at(5, 3), kObstacleValue);
  EXPECT_EQ(env.knowledge().at(3, 3), kFreeValue);
}

}  // namespace
}  // namespace surveyor::sim
