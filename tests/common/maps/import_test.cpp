#include "common/maps/import.hpp"

#include <cstdlib>

#include <gtest/gtest.h>

#include "common/maps/generate.hpp"
#include "common/maps/invariants.hpp"
#include "common/maps/render.hpp"
#include "common/maps/stats.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"

namespace surveyor::maps {
namespace {

using surveyor::testing::error_of;
using surveyor::testing::TempDir;

// The source tree this binary was built from (a compile definition of every test).
std::filesystem::path source_dir() { return SURVEYOR_TEST_SOURCE_DIR; }

std::filesystem::path test_data(const char* name) { return source_dir() / "tests/data/maps" / name; }

// A DungeonMaps-style picture: 127-gray background, a 195-gray room of 4 x 3 blocks of 8 px, one
// yellow (255, 216, 0) start block, and a stray free block far away that is not connected.
RgbImage dungeon_picture() {
  RgbImage image{64, 48, std::vector<std::uint8_t>(64 * 48 * 3, 127)};
  auto block = [&](int cx, int cy, std::array<std::uint8_t, 3> c) {
    for (int y = cy * 8; y < cy * 8 + 8; ++y) {
      for (int x = cx * 8; x < cx * 8 + 8; ++x) {
        const auto i = static_cast<std::size_t>(y * 64 + x) * 3;
        image.rgb[i] = c[0];
        image.rgb[i + 1] = c[1];
        image.rgb[i + 2] = c[2];
      }
    }
  };
  for (int cy = 1; cy <= 3; ++cy) {
    for (int cx = 1; cx <= 4; ++cx) block(cx, cy, {195, 195, 194});
  }
  block(2, 2, {255, 216, 0});
  block(7, 5, {195, 195, 194});
  return image;
}

TEST(Import, PngExportRoundTripsEveryMapKind) {
  TempDir dir;
  for (const Map& map : {generate_map(MapKind::kD1, 2, 0), generate_map(MapKind::kD2, 2, 3)}) {
    write_png(render_map(map, 1), dir.file("m.png"));
    const Map back = import_png(dir.file("m.png"));
    EXPECT_EQ(back.obstacle, map.obstacle);
    EXPECT_EQ(back.building, map.building);
    EXPECT_EQ(back.start, map.start);
    EXPECT_EQ(back.name, "m");
  }
}

TEST(Import, PngDownscaleMergesBlocks) {
  TempDir dir;
  const Map map = generate_map(MapKind::kD2, 2, 5);
  write_png(render_map(map, 4), dir.file("big.png"));
  const Map back = import_png(dir.file("big.png"), 4);
  EXPECT_EQ(back.obstacle, map.obstacle);
  EXPECT_EQ(back.start, map.start);
}

TEST(Import, SyntheticDungeonKeepsTheConnectedRoomAndItsWalls) {
  TempDir dir;
  write_png(dungeon_picture(), dir.file("d.png"));
  const Map map = import_dungeon(dir.file("d.png"));
  EXPECT_EQ(map.width, 8);
  EXPECT_EQ(map.height, 6);
  EXPECT_EQ(map.start, (Cell{2, 2}));
  EXPECT_FALSE(map.is_building(7, 5));                     // the unconnected free block is outside
  EXPECT_EQ(map.building_cells() - map.wall_cells(), 12);  // the 4 x 3 room
  EXPECT_EQ(map.wall_cells(), 2 * 4 + 2 * 3);              // its sides, not its corners
  EXPECT_EQ(invariant_violation(map), "");
}

TEST(Import, DungeonWithoutStartMarkerIsRejected) {
  TempDir dir;
  RgbImage image = dungeon_picture();
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    if (image.rgb[i] == 255) image.rgb[i] = image.rgb[i + 1] = image.rgb[i + 2] = 195;
  }
  write_png(image, dir.file("nostart.png"));
  EXPECT_NE(error_of([&] { (void)import_dungeon(dir.file("nostart.png")); }).find("nostart.png: no start marker"),
            std::string::npos);
}

TEST(Import, RealDungeonMapsBecomeEightyBySixtyCells) {
  for (const char* name : {"1.png", "200.png"}) {
    const auto path = source_dir() / "../shared/data/dungeon_maps/train" / name;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "no DungeonMaps at " << path;
    const Map map = import_dungeon(path);
    EXPECT_EQ(map.width, 80);
    EXPECT_EQ(map.height, 60);
    EXPECT_EQ(invariant_violation(map), "") << name;
    EXPECT_GT(map.building_cells(), 500) << name;
    EXPECT_FALSE(map.is_obstacle(map.start.x, map.start.y));
  }
}

TEST(Import, HouseExpoLShapeIsRasterisedWithOutlineWalls) {
  const Map map = import_houseexpo(test_data("houseexpo_l_shape.json"), 0.5);
  EXPECT_EQ(map.name, "l_shape");
  EXPECT_EQ(map.width, 12 + 4);
  EXPECT_EQ(map.height, 12 + 4);
  EXPECT_EQ(map.building_cells() - map.wall_cells(), 108);
  EXPECT_EQ(map.wall_cells(), 47);
  EXPECT_FALSE(outline_convex(map));
  EXPECT_EQ(invariant_violation(map), "");
  for (int x = 0; x < map.width; ++x) EXPECT_FALSE(map.is_building(x, 0));  // the outside ring
}

TEST(Import, HouseExpoWithoutBboxUsesTheVerticesExtent) {
  const Map map = import_houseexpo(test_data("houseexpo_square.json"), 0.25);
  EXPECT_EQ(map.width, 8 + 4);
  EXPECT_EQ(map.building_cells() - map.wall_cells(), 64);
  EXPECT_TRUE(outline_convex(map));
  EXPECT_EQ(map.name, "houseexpo_square");
}

TEST(Import, BadHouseExpoFilesAreRejectedNamingFileAndProblem) {
  const std::pair<const char*, const char*> cases[] = {
      {"houseexpo_no_verts.json", "missing field 'verts'"},
      {"houseexpo_bad_verts.json", "verts[1] is not an [x, y] pair"},
      {"houseexpo_two_verts.json", "at least 3"},
      {"houseexpo_broken.json", "invalid JSON"},
      {"houseexpo_absent.json", "cannot open file"},
  };
  for (const auto& [file, problem] : cases) {
    const std::string msg = error_of([&, f = file] { (void)import_houseexpo(test_data(f), 0.25); });
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    EXPECT_NE(msg.find(problem), std::string::npos) << msg;
  }
  EXPECT_NE(error_of([&] { (void)import_houseexpo(test_data("houseexpo_square.json"), 0.0); }).find("resolution"),
            std::string::npos);
  EXPECT_NE(error_of([&] { (void)import_houseexpo(test_data("houseexpo_square.json"), 1e-6); }).find("exceed"),
            std::string::npos);
}

TEST(Import, UnreadableImagesAreRejected) {
  TempDir dir;
  const auto path = dir.write("fake.png", "not a png at all");
  EXPECT_NE(error_of([&] { (void)import_png(path); }).find("fake.png"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)import_dungeon(dir.file("none.png")); }).find("none.png"), std::string::npos);
}

}  // namespace
}  // namespace surveyor::maps
