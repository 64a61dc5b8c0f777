// tools/experiments/move_starts.py (the moved-start map sets of docs/RESULTS.md "Planner presets per map"):
// what it writes, read back by the C++ reader, and every input it refuses.
#include <zlib.h>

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

namespace surveyor {
namespace {

using testing::CliResult;
using testing::run_command;
using testing::TempDir;

CliResult run_script(const TempDir& dir, const std::string& args) {
  return run_command(
      dir, "python3 '" + std::string(SURVEYOR_TEST_SOURCE_DIR) + "/tools/experiments/move_starts.py' " + args);
}

void expect_script_failure(const TempDir& dir, const std::string& args, const std::string& needle) {
  const CliResult r = run_script(dir, args);
  EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << args << "\n" << r.output;
}

void write_bytes(const std::filesystem::path& path, const std::vector<std::uint8_t>& bytes) {
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

void put_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

void put_u64(std::vector<std::uint8_t>& b, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

// A map-set file whose header and zlib stream are sound around `payload` (which need not be).
std::vector<std::uint8_t> file_around(const std::vector<std::uint8_t>& payload) {
  uLongf size = compressBound(static_cast<uLong>(payload.size()));
  std::vector<std::uint8_t> z(size);
  EXPECT_EQ(compress2(z.data(), &size, payload.data(), static_cast<uLong>(payload.size()), 6), Z_OK);
  z.resize(size);
  std::vector<std::uint8_t> f(32, 0);
  std::copy_n("SVYMAPS", 8, f.begin());
  put_u32(f, 8, maps::kMapSetVersion);
  put_u32(f, 12, static_cast<std::uint32_t>(crc32(0, payload.data(), static_cast<uInt>(payload.size()))));
  put_u64(f, 16, payload.size());
  put_u64(f, 24, z.size());
  f.insert(f.end(), z.begin(), z.end());
  return f;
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
  std::vector<std::uint8_t> bytes(good.begin(), good.end());
  auto version = bytes;
  put_u32(version, 8, 2);
  write_bytes(dir.file("version.mapset"), version);
  expect_script_failure(dir, dir.file("version.mapset").string() + " " + out + " 1", "map-set version 2");

  auto corrupt = bytes;
  std::fill(corrupt.begin() + 32, corrupt.begin() + 40, std::uint8_t{0xAB});
  write_bytes(dir.file("corrupt.mapset"), corrupt);
  expect_script_failure(dir, dir.file("corrupt.mapset").string() + " " + out + " 1", "corrupt zlib stream");

  auto truncated = bytes;
  truncated.resize(bytes.size() - 20);
  write_bytes(dir.file("truncated.mapset"), truncated);
  expect_script_failure(dir, dir.file("truncated.mapset").string() + " " + out + " 1", "truncated.mapset");

  auto crc = bytes;
  put_u32(crc, 12, ~static_cast<std::uint32_t>(crc[12] | crc[13] << 8 | crc[14] << 16 | crc[15] << 24));
  write_bytes(dir.file("crc.mapset"), crc);
  expect_script_failure(dir, dir.file("crc.mapset").string() + " " + out + " 1", "CRC or length mismatch");

  // Sound header and stream around a payload that ends inside the first map.
  const std::vector<std::uint8_t> payload = {2, 0, 'd', '2', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 3, 0};
  write_bytes(dir.file("short.mapset"), file_around(payload));
  expect_script_failure(dir, dir.file("short.mapset").string() + " " + out + " 1", "data ends early at byte");

  auto trailing = std::vector<std::uint8_t>{2, 0, 'd', '2', 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 9, 9};
  write_bytes(dir.file("trailing.mapset"), file_around(trailing));
  expect_script_failure(dir, dir.file("trailing.mapset").string() + " " + out + " 1", "2 bytes after the last map");

  expect_script_failure(dir, in.string() + " " + dir.file("no/such/dir/out.mapset").string() + " 1",
                        "no/such/dir/out.mapset: No such file");
}

}  // namespace
}  // namespace surveyor
