// tools/experiments/move_starts.py (the moved-start map sets of docs/RESULTS.md "Planner presets per map"):
// what it writes, read back by the C++ reader, and every input it refuses.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/maps/generate.hpp"
#include "common/maps/map_set.hpp"
#include "common/util/atomic_file.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/map_set_file.hpp"

namespace surveyor {
namespace {

using testing::CliResult;
using testing::map_set_container;
using testing::TempDir;

CliResult run_script(const TempDir& dir, const std::string& args) {
  return testing::run_python_script(dir, "move_starts.py", args);
}

void expect_script_failure(const TempDir& dir, const std::string& args, const std::string& needle) {
  testing::expect_script_refusal(dir, "move_starts.py", args, needle);
}

int chebyshev(Cell a, Cell b) { return std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)); }

TEST(MoveStartsScript, MovesEveryStartToAFarReachableCellOfTheSameBuilding) {
  TempDir dir;
  const maps::MapSet in = maps::generate_map_set(maps::MapKind::kD1, 4, 1000);
  maps::write_map_set(dir.file("in.mapset"), in);
  const std::string args = dir.file("in.mapset").string() + " " + dir.file("out.mapset").string() + " 7";
  const CliResult r = run_script(dir, args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const maps::MapSet out = maps::read_map_set(dir.file("out.mapset"));  // also runs validate_map
  EXPECT_EQ(out.kind, in.kind);
  EXPECT_EQ(out.seed, in.seed);
  EXPECT_EQ(out.source, in.source);
  ASSERT_EQ(out.maps.size(), in.maps.size());
  for (std::size_t i = 0; i < in.maps.size(); ++i) {
    const Map& a = in.maps[i];
    const Map& b = out.maps[i];
    EXPECT_EQ(b.name, a.name);
    EXPECT_EQ(b.obstacle, a.obstacle);
    EXPECT_EQ(b.building, a.building);
    EXPECT_GE(chebyshev(a.start, b.start), 15) << a.name;
    EXPECT_TRUE(all_free_cells_reachable(b)) << a.name;  // d1 buildings are connected, so b.start reaches a.start
  }
  // The same seed gives the same starts; another seed others.
  ASSERT_EQ(run_script(dir, dir.file("in.mapset").string() + " " + dir.file("again.mapset").string() + " 7").exit_code,
            0);
  EXPECT_EQ(read_file(dir.file("again.mapset")), read_file(dir.file("out.mapset")));
  ASSERT_EQ(run_script(dir, dir.file("in.mapset").string() + " " + dir.file("other.mapset").string() + " 8").exit_code,
            0);
  EXPECT_NE(read_file(dir.file("other.mapset")), read_file(dir.file("out.mapset")));
}

TEST(MoveStartsScript, BadInputsExitOneNamingTheProblem) {
  TempDir dir;
  const auto in = dir.file("in.mapset");
  maps::write_map_set(in, maps::generate_map_set(maps::MapKind::kD2, 1, 1000));
  const std::string out = dir.file("out.mapset").string();
  expect_script_failure(dir, in.string() + " " + out, "usage: move_starts.py");
  expect_script_failure(dir, in.string() + " " + out + " -3", "SEED a non-negative integer");
  expect_script_failure(dir, dir.file("missing.mapset").string() + " " + out + " 1", "missing.mapset: No such file");

  write_file_atomically(dir.file("text.mapset"), "not a map set at all, just text of some length\n");
  expect_script_failure(dir, dir.file("text.mapset").string() + " " + out + " 1", "not a map-set file");

  const std::string good = read_file(in);
  auto version = good;
  version[8] = 2;  // the low byte of the little-endian u32 version, 1
  write_file_atomically(dir.file("version.mapset"), version);
  expect_script_failure(dir, dir.file("version.mapset").string() + " " + out + " 1", "map-set version 2");

  auto corrupt = good;
  std::fill(corrupt.begin() + 32, corrupt.begin() + 40, '\xAB');
  write_file_atomically(dir.file("corrupt.mapset"), corrupt);
  expect_script_failure(dir, dir.file("corrupt.mapset").string() + " " + out + " 1", "corrupt zlib stream");

  write_file_atomically(dir.file("truncated.mapset"), good.substr(0, good.size() - 20));
  expect_script_failure(dir, dir.file("truncated.mapset").string() + " " + out + " 1", "truncated.mapset");

  auto crc = good;
  crc[12] = static_cast<char>(crc[12] ^ 0xFF);  // a byte of the payload's CRC-32
  write_file_atomically(dir.file("crc.mapset"), crc);
  expect_script_failure(dir, dir.file("crc.mapset").string() + " " + out + " 1", "CRC or length mismatch");

  // Sound header and stream around a payload that ends inside the first map.
  const std::vector<std::uint8_t> payload = {2, 0, 'd', '2', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 3, 0};
  write_file_atomically(dir.file("short.mapset"), map_set_container(payload));
  expect_script_failure(dir, dir.file("short.mapset").string() + " " + out + " 1", "data ends early at byte");

  auto trailing = std::vector<std::uint8_t>{2, 0, 'd', '2', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 9, 9};
  write_file_atomically(dir.file("trailing.mapset"), map_set_container(trailing));
  expect_script_failure(dir, dir.file("trailing.mapset").string() + " " + out + " 1", "2 bytes after the last map");

  expect_script_failure(dir, in.string() + " " + dir.file("no/such/dir/out.mapset").string() + " 1",
                        "no/such/dir/out.mapset: No such file");
}

}  // namespace
}  // namespace surveyor
