// Runs the real `surveyor maps ...` binary: good paths produce files, bad inputs exit 1 with a message on
// stderr that names the offending file, and nothing crashes.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "common/util/atomic_file.hpp"
#include "tests/support/cli.hpp"

namespace surveyor {
namespace {

using testing::TempDir;

using testing::run_surveyor;

using testing::expect_cli_failure;

TEST(MapsCli, GenerateStatsExportImportRenderWorkEndToEnd) {
  TempDir dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 5 --seed 1 --out " + set).exit_code, 0);
  const testing::CliResult stats = run_surveyor(dir, "maps stats " + set);
  EXPECT_EQ(stats.exit_code, 0);
  EXPECT_NE(stats.output.find("3,720 (0) cells"), std::string::npos) << stats.output;
  const testing::CliResult json = run_surveyor(dir, "maps stats --json " + set);
  EXPECT_NE(json.output.find("\"maps\": 5"), std::string::npos) << json.output;

  const std::string yaml = dir.file("m.yaml").string();
  ASSERT_EQ(run_surveyor(dir, "maps export " + set + " --index 2 --format ros --out " + yaml).exit_code, 0);
  ASSERT_EQ(
      run_surveyor(dir, "maps export " + set + " --index 3 --format png --out " + dir.file("m.png").string()).exit_code,
      0);
  const std::string back = dir.file("back.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps import --format ros " + yaml + " --out " + back).exit_code, 0);
  ASSERT_EQ(run_surveyor(dir, "maps import --format png " + dir.file("m.png").string() + " --out " + back).exit_code,
            0);
  const testing::CliResult back_stats = run_surveyor(dir, "maps stats " + back);
  EXPECT_NE(back_stats.output.find("kind: imported"), std::string::npos) << back_stats.output;

  ASSERT_EQ(run_surveyor(dir, "maps render " + set + " --out " + dir.file("png").string() + " --limit 2").exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir.file("png/00001.png")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("png/00002.png")));
}

TEST(MapsCli, BadGeneratorArgumentsExitOneNamingThem) {
  TempDir dir;
  const std::string out = dir.file("x.maps").string();
  expect_cli_failure(dir, "maps generate --kind d3 --count 5 --seed 1 --out " + out, "'d3'");
  expect_cli_failure(dir, "maps generate --kind d1 --count 0 --seed 1 --out " + out, "--count 0");
  expect_cli_failure(dir, "maps generate --kind d1 --count 1 --seed 1 --out " + dir.file("no/dir/x.maps").string(),
                     "x.maps");
}

TEST(MapsCli, MissingAndTruncatedMapSetsExitOneNamingTheFile) {
  TempDir dir;
  expect_cli_failure(dir, "maps stats " + dir.file("absent.maps").string(), "absent.maps");
  const std::string set = dir.file("full.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d2 --count 3 --seed 1 --out " + set).exit_code, 0);
  const std::string data = read_file(set);
  const auto cut = dir.write("cut.maps", data.substr(0, data.size() - 10));
  expect_cli_failure(dir, "maps stats " + cut.string(), "cut.maps: truncated");
  expect_cli_failure(dir, "maps render " + cut.string() + " --out " + dir.file("r").string(), "cut.maps");
  expect_cli_failure(dir, "maps export " + set + " --index 7 --format png --out " + dir.file("p.png").string(),
                     "--index 7");
}

TEST(MapsCli, BadImportsExitOneNamingTheFileAndProblem) {
  TempDir dir;
  const std::string out = " --out " + dir.file("i.maps").string();
  const std::string yaml =
      "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  dir.write("m.pgm", std::string("P5\n3 1\n200\n") + '\xfe' + '\0' + '\xfe');
  expect_cli_failure(dir, "maps import --format ros " + dir.write("m.yaml", yaml).string() + out,
                     "m.pgm: bad PGM: maxval 200");
  dir.write("w.pgm", std::string("P5\n2 1\n255\n") + std::string(2, '\0'));
  expect_cli_failure(
      dir, "maps import --format ros " + dir.write("w.yaml", "image: w.pgm\n" + yaml.substr(13)).string() + out,
      "w.yaml: map has no free cell");
  dir.write("s.pgm", std::string("P5\n2 1\n255\n") + '\xfe' + '\0');
  const auto start_yaml = dir.write("s.yaml", "image: s.pgm\n" + yaml.substr(13) + "surveyor_start: [1, 0]\n");
  expect_cli_failure(dir, "maps import --format ros " + start_yaml.string() + out,
                     "s.yaml: start (1, 0) is inside a wall");
  const auto no_verts = dir.write("nv.json", "{\"id\": \"x\"}");
  expect_cli_failure(dir, "maps import --format houseexpo " + no_verts.string() + out,
                     "nv.json: missing field 'verts'");
  expect_cli_failure(dir, "maps import --format dungeon " + dir.file("gone.png").string() + out, "gone.png");
  expect_cli_failure(dir, "maps import --format bmp " + no_verts.string() + out, "'bmp'");
  EXPECT_FALSE(std::filesystem::exists(dir.file("i.maps")));
}

}  // namespace
}  // namespace surveyor
