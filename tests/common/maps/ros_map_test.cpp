#include "common/maps/ros_map.hpp"

#include <gtest/gtest.h>

#include "common/maps/generate.hpp"
#include "common/maps/pgm.hpp"
#include "common/util/atomic_file.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::maps {
namespace {

using surveyor::testing::error_of;
using surveyor::testing::TempDir;

constexpr const char* kYaml =
    "image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
    "free_thresh: 0.196\nmode: trinary\n";

// A 4 x 3 PGM: an outside ring (205) around two free cells (254) and one wall (0).
std::string small_pgm() {
  const std::uint8_t px[12] = {205, 205, 205, 205, 205, 254, 254, 205, 205, 0, 205, 205};
  return std::string("P5\n4 3\n255\n") + std::string(reinterpret_cast<const char*>(px), 12);
}

TEST(RosMap, ExportThenImportGivesTheSameMap) {
  TempDir dir;
  for (const Map& map : {generate_map(MapKind::kD1, 1, 0), generate_map(MapKind::kD2, 1, 4)}) {
    write_ros_map(map, dir.file("out.yaml"));
    ASSERT_TRUE(std::filesystem::exists(dir.file("out.pgm")));
    const Map back = read_ros_map(dir.file("out.yaml"));
    EXPECT_EQ(back.name, map.name);
    EXPECT_EQ(back.width, map.width);
    EXPECT_EQ(back.obstacle, map.obstacle);
    EXPECT_EQ(back.building, map.building);
    EXPECT_EQ(back.start, map.start);
  }
}

TEST(RosMap, ThresholdsFollowMapServerAndUnknownIsOutside) {
  TempDir dir;
  dir.write("m.pgm", small_pgm());
  const Map map = read_ros_map(dir.write("m.yaml", std::string(kYaml) + "surveyor_start: [2, 1]\n"));
  EXPECT_EQ(map.width, 4);
  EXPECT_EQ(map.height, 3);
  EXPECT_EQ(map.building_cells(), 3);  // two free cells and the wall below one of them
  EXPECT_EQ(map.wall_cells(), 1);
  EXPECT_EQ(map.start, (Cell{2, 1}));
  EXPECT_FALSE(map.is_building(0, 0));
}

TEST(RosMap, WithoutAStartTheFreeCellNearestTheCentreIsUsed) {
  TempDir dir;
  dir.write("m.pgm", small_pgm());
  const Map map = read_ros_map(dir.write("m.yaml", kYaml));
  EXPECT_EQ(map.start, (Cell{1, 1}));  // centroid (1.5, 1): the first of two equally near cells
}

TEST(RosMap, AsciiPgmIsAccepted) {
  const GrayImage image = parse_pgm("P2\n# comment\n3 1\n255\n0 128\n255\n", "a.pgm");
  EXPECT_EQ(image.width, 3);
  EXPECT_EQ(image.pixels, (std::vector<std::uint8_t>{0, 128, 255}));
}

TEST(RosMap, MalformedPgmHeadersAreRejectedNamingTheFile) {
  const std::pair<std::string, std::string> cases[] = {
      {"P6\n1 1\n255\n\x01", "magic"},
      {"P5\n0 1\n255\n", "width 0"},
      {"P5\n1 99999\n255\n", "height 99999"},
      {"P5\n2 2\n65535\n", "maxval 65535"},
      {"P5\n2 x\n255\n", "height is not a number"},
      {"P5\n2 2\n", "ends before the maxval"},
      {"P5\n2 2\n255\n\x01\x02\x03", "pixel data is 3 bytes, expected 4"},
      {"P5\n1 1\n255\n\x01\x02\x03", "unexpected bytes"},
      {"P2\n2 2\n255\n1 2 3\n", "ends after 3 of 4 pixels"},
      {"P2\n1 1\n255\n300\n", "pixel value 300"},
  };
  for (const auto& [data, problem] : cases) {
    const std::string msg = error_of([d = data] { (void)parse_pgm(d, "bad.pgm"); });
    EXPECT_NE(msg.find("bad.pgm: bad PGM"), std::string::npos) << msg;
    EXPECT_NE(msg.find(problem), std::string::npos) << msg;
  }
}

TEST(RosMap, RandomlyCorruptedPgmsThrowAndNeverCrash) {
  const std::string good = "P2\n# c\n4 3\n255\n" + std::string("205 205 205 205 205 254 254 205 205 0 205 205\n");
  std::uint64_t state = 99;
  for (int trial = 0; trial < 500; ++trial) {
    std::string bad = trial % 2 == 0 ? good : small_pgm();
    for (int k = 0; k < 1 + trial % 3; ++k) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      bad[static_cast<std::size_t>((state >> 33) % bad.size())] = static_cast<char>(state >> 17);
    }
    try {
      (void)parse_pgm(bad, "fuzz.pgm");
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("fuzz.pgm"), std::string::npos);
    }
  }
}

TEST(RosMap, YamlWithMissingOrBadFieldsIsRejected) {
  TempDir dir;
  dir.write("m.pgm", small_pgm());
  const std::pair<std::string, std::string> cases[] = {
      {"resolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
       "missing field 'image'"},
      {"image: m.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
       "missing field 'resolution'"},
      {"image: m.pgm\nresolution: fast\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
       "'resolution' has the wrong type"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
       "origin needs 3"},
      {"image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.1\nfree_thresh: 0.5\n",
       "thresholds"},
      {std::string(kYaml) + "surveyor_start: [3]\n", "surveyor_start needs"},
      {"image: [unclosed\n", "invalid YAML"},
      {"just a string\n", "expected a mapping"},
  };
  for (const auto& [yaml, problem] : cases) {
    const auto path = dir.write("bad.yaml", yaml);
    const std::string msg = error_of([&] { (void)read_ros_map(path); });
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find(problem), std::string::npos) << msg;
  }
}

TEST(RosMap, MissingImageNoFreeCellAndStartInAWallAreRejected) {
  TempDir dir;
  const auto yaml = dir.write("m.yaml", kYaml);
  EXPECT_NE(error_of([&] { (void)read_ros_map(yaml); }).find("m.pgm: cannot open file"), std::string::npos);
  dir.write("m.pgm", std::string("P5\n2 1\n255\n") + std::string(2, '\0'));
  EXPECT_NE(error_of([&] { (void)read_ros_map(yaml); }).find("m.yaml: map has no free cell"), std::string::npos);
  dir.write("m.pgm", small_pgm());
  const auto walled = dir.write("w.yaml", std::string(kYaml) + "surveyor_start: [1, 2]\n");
  EXPECT_NE(error_of([&] { (void)read_ros_map(walled); }).find("w.yaml: start (1, 2) is inside a wall"),
            std::string::npos);
  const auto off = dir.write("o.yaml", std::string(kYaml) + "surveyor_start: [9, 9]\n");
  EXPECT_NE(error_of([&] { (void)read_ros_map(off); }).find("outside the 4x3 grid"), std::string::npos);
}

}  // namespace
}  // namespace surveyor::maps
