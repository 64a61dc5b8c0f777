#include "common/maps/generate.hpp"

#include <gtest/gtest.h>

#include "common/maps/invariants.hpp"
#include "common/maps/stats.hpp"

namespace surveyor::maps {
namespace {

constexpr int kSampleMaps = 200;

bool same_map(const Map& a, const Map& b) {
  return a.name == b.name && a.width == b.width && a.height == b.height && a.obstacle == b.obstacle &&
         a.building == b.building && a.start == b.start;
}

TEST(Generate, SameKindSeedAndIndexGiveTheSameMapWhateverTheCount) {
  for (const MapKind kind : {MapKind::kD1, MapKind::kD2}) {
    const MapSet small = generate_map_set(kind, 3, 42);
    const MapSet large = generate_map_set(kind, 10, 42);
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(same_map(small.maps[static_cast<std::size_t>(i)], large.maps[static_cast<std::size_t>(i)]));
      EXPECT_TRUE(same_map(small.maps[static_cast<std::size_t>(i)], generate_map(kind, 42, i)));
    }
  }
}

TEST(Generate, DifferentSeedsAndIndicesGiveDifferentMaps) {
  EXPECT_FALSE(same_map(generate_map(MapKind::kD1, 1, 0), generate_map(MapKind::kD1, 2, 0)));
  EXPECT_NE(generate_map(MapKind::kD1, 1, 0).obstacle, generate_map(MapKind::kD1, 1, 1).obstacle);
  EXPECT_NE(generate_map(MapKind::kD2, 1, 0).obstacle, generate_map(MapKind::kD2, 1, 1).obstacle);
}

TEST(Generate, NamesAndSetHeaderRecordKindSeedAndIndex) {
  const MapSet set = generate_map_set(MapKind::kD2, 2, 7);
  EXPECT_EQ(set.kind, "d2");
  EXPECT_EQ(set.seed, 7u);
  EXPECT_TRUE(set.generated());
  EXPECT_EQ(set.maps[1].name, "d2-s7-00001");
}

TEST(Generate, RejectsUnknownKindsAndNonPositiveCounts) {
  EXPECT_EQ(parse_map_kind("D1"), MapKind::kD1);
  EXPECT_EQ(parse_map_kind("d2"), MapKind::kD2);
  EXPECT_THROW((void)parse_map_kind("d3"), std::invalid_argument);
  EXPECT_THROW((void)generate_map_set(MapKind::kD1, 0, 1), std::invalid_argument);
  EXPECT_THROW((void)generate_map(MapKind::kD1, 1, -1), std::invalid_argument);
}

TEST(Generate, EveryMapIsReachableAndEveryWallSeeable) {
  for (const MapKind kind : {MapKind::kD1, MapKind::kD2}) {
    for (int i = 0; i < kSampleMaps; ++i) {
      const Map map = generate_map(kind, 3, i);
      EXPECT_EQ(invariant_violation(map), "");
      EXPECT_TRUE(all_free_cells_reachable(map));
      EXPECT_TRUE(every_wall_seeable(map));
      EXPECT_TRUE(map.is_building(map.start.x, map.start.y) && !map.is_obstacle(map.start.x, map.start.y));
    }
  }
}

TEST(Generate, D1MatchesThePapersStatistics) {
  const MapSetStats s = compute_stats(generate_map_set(MapKind::kD1, kSampleMaps, 5));
  EXPECT_EQ(s.concave, 0);
  EXPECT_DOUBLE_EQ(s.size_mean, 3720.0);
  EXPECT_DOUBLE_EQ(s.size_std, 0.0);
  EXPECT_NEAR(s.walls_mean, 0.073, 0.005);
  EXPECT_GT(s.walls_std, 0.002);
  EXPECT_LT(s.walls_std, 0.006);
  const Map map = generate_map(MapKind::kD1, 5, 0);
  EXPECT_EQ(map.width, 62);
  EXPECT_EQ(map.height, 64);
}

TEST(Generate, D2MatchesThePapersStatistics) {
  const MapSetStats s = compute_stats(generate_map_set(MapKind::kD2, kSampleMaps, 5));
  EXPECT_NEAR(s.size_mean, 2140.0, 300.0);
  EXPECT_GE(s.size_std, 600.0);
  EXPECT_NEAR(s.walls_mean, 0.039, 0.01);
  EXPECT_GT(s.walls_std, 0.01);
  EXPECT_GT(s.concave, kSampleMaps / 4);  // L, T, U, ... outlines
  EXPECT_GT(s.convex, kSampleMaps / 10);  // plain rectangles
}

}  // namespace
}  // namespace surveyor::maps
