#include "common/grid/map.hpp"

#include <gtest/gtest.h>

#include "common/grid/moves.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor {
namespace {

using testing::map_from_ascii;

TEST(Map, CountsBuildingAndWallCells) {
  const Map map = map_from_ascii({"   ", " S#", " .."});
  EXPECT_EQ(map.building_cells(), 4);
  EXPECT_EQ(map.wall_cells(), 1);
  EXPECT_NO_THROW(validate_map(map, "t"));
}

TEST(Map, ValidationNamesSourceAndProblem) {
  Map map = map_from_ascii({"S#", ".."});
  map.start = Cell{1, 0};
  try {
    validate_map(map, "my.map");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "my.map: start (1, 0) is inside a wall");
  }
  map.start = Cell{5, 0};
  EXPECT_THROW(validate_map(map, "x"), std::runtime_error);
  Map walls = map_from_ascii({"##", "##"});
  EXPECT_THROW(validate_map(walls, "x"), std::runtime_error);
  Map outside = map_from_ascii({"S."});
  outside.building[1] = 0;
  EXPECT_THROW(validate_map(outside, "x"), std::runtime_error);
}

TEST(Moves, DiagonalNeedsBothOrthogonalCellsFree) {
  const Map map = map_from_ascii({"S#", ".."});
  // From (0,0) down-right to (1,1) passes between (1,0) (wall) and (0,1) (free): blocked.
  EXPECT_FALSE(move_allowed(map.obstacle.data(), map.width, map.height, Cell{0, 0}, 3));
  EXPECT_TRUE(move_allowed(map.obstacle.data(), map.width, map.height, Cell{0, 0}, 4));
  EXPECT_FALSE(move_allowed(map.obstacle.data(), map.width, map.height, Cell{0, 0}, 2));  // into the wall
  EXPECT_FALSE(move_allowed(map.obstacle.data(), map.width, map.height, Cell{0, 0}, 0));  // off the grid
}

TEST(Map, ReachabilityFollowsTheMoveRule) {
  // The lower-right cell is only diagonally adjacent to the start through a wall corner.
  EXPECT_FALSE(all_free_cells_reachable(map_from_ascii({"S#", "#."})));
  EXPECT_TRUE(all_free_cells_reachable(map_from_ascii({"S.", "#."})));
}

}  // namespace
}  // namespace surveyor
