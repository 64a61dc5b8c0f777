#include "common/maps/map_set.hpp"

#include <zlib.h>

#include <gtest/gtest.h>

#include "common/maps/byte_io.hpp"
#include "common/maps/generate.hpp"
#include "common/util/atomic_file.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/map_set_file.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::maps {
namespace {

using surveyor::testing::error_of;
using surveyor::testing::map_set_container;
using surveyor::testing::TempDir;

// Payload holding one 2 x 1 map whose cells and start the caller chooses.
std::vector<std::uint8_t> one_map_payload(std::uint8_t obstacle_bits, std::uint16_t start_x, std::uint16_t width = 2) {
  detail::ByteWriter p;
  p.str16("imported");
  p.u64(0);
  p.str32("test");
  p.u32(1);
  p.str16("tiny");
  p.u16(width);
  p.u16(1);
  p.u16(start_x);
  p.u16(0);
  p.u8(obstacle_bits);
  p.u8(0x03);  // both cells inside the building
  return p.buffer();
}

TEST(MapSet, RoundTripKeepsEveryMapAndTheHeader) {
  TempDir dir;
  MapSet set = generate_map_set(MapKind::kD2, 20, 11);
  set.maps.push_back(testing::map_from_ascii({"   ", " S#", " .."}, "odd size"));
  write_map_set(dir.file("a.maps"), set);
  const MapSet back = read_map_set(dir.file("a.maps"));
  EXPECT_EQ(back.kind, "d2");
  EXPECT_EQ(back.seed, 11u);
  EXPECT_EQ(back.source, "generated");
  ASSERT_EQ(back.maps.size(), set.maps.size());
  for (std::size_t i = 0; i < set.maps.size(); ++i) {
    EXPECT_EQ(back.maps[i].name, set.maps[i].name);
    EXPECT_EQ(back.maps[i].width, set.maps[i].width);
    EXPECT_EQ(back.maps[i].obstacle, set.maps[i].obstacle);
    EXPECT_EQ(back.maps[i].building, set.maps[i].building);
    EXPECT_EQ(back.maps[i].start, set.maps[i].start);
  }
}

TEST(MapSet, D1MapsTakeUnderAKilobyteEach) {
  TempDir dir;
  write_map_set(dir.file("d1.maps"), generate_map_set(MapKind::kD1, 200, 1));
  EXPECT_LT(std::filesystem::file_size(dir.file("d1.maps")), 200u * 1024u);
}

TEST(MapSet, MissingFileNamesThePath) {
  TempDir dir;
  const std::string msg = error_of([&] { (void)read_map_set(dir.file("absent.maps")); });
  EXPECT_NE(msg.find("absent.maps"), std::string::npos) << msg;
}

TEST(MapSet, AnEmptySetIsRefusedWhereMapsAreNeededAndSetsDescribeThemselves) {
  TempDir dir;
  MapSet empty;
  write_map_set(dir.file("empty.maps"), empty);
  EXPECT_TRUE(read_map_set(dir.file("empty.maps")).maps.empty());
  const std::string msg = error_of([&] { (void)read_nonempty_map_set(dir.file("empty.maps")); });
  EXPECT_NE(msg.find("empty.maps: map set holds no maps"), std::string::npos) << msg;
  const MapSet d1 = generate_map_set(MapKind::kD1, 3, 7);
  EXPECT_EQ(describe_map_set(dir.file("d1.maps"), d1), "d1.maps (kind d1, seed 7, 3 maps)");
  MapSet imported;
  imported.maps.push_back(testing::map_from_ascii({"S."}, "tiny"));
  EXPECT_EQ(describe_map_set("/x/y/plans.maps", imported), "plans.maps (imported, 1 maps)");
}

TEST(MapSet, TruncatedFilesAreRejectedAtEveryLength) {
  TempDir dir;
  write_map_set(dir.file("full.maps"), generate_map_set(MapKind::kD1, 3, 1));
  const std::string full = read_file(dir.file("full.maps"));
  for (const std::size_t keep :
       {std::size_t{0}, std::size_t{5}, std::size_t{31}, std::size_t{32}, full.size() / 2, full.size() - 1}) {
    const auto path = dir.write("cut.maps", full.substr(0, keep));
    const std::string msg = error_of([&] { (void)read_map_set(path); });
    EXPECT_NE(msg.find("cut.maps"), std::string::npos) << keep;
    EXPECT_NE(msg.find("truncated"), std::string::npos) << keep << ": " << msg;
  }
}

TEST(MapSet, BadMagicVersionAndTrailingBytesAreRejected) {
  TempDir dir;
  write_map_set(dir.file("ok.maps"), generate_map_set(MapKind::kD1, 2, 1));
  std::string data = read_file(dir.file("ok.maps"));
  std::string bad = data;
  bad[0] = 'X';
  EXPECT_NE(error_of([&] { (void)read_map_set(dir.write("m.maps", bad)); }).find("bad magic"), std::string::npos);
  bad = data;
  bad[8] = 9;
  EXPECT_NE(error_of([&] { (void)read_map_set(dir.write("v.maps", bad)); }).find("version 9"), std::string::npos);
  EXPECT_NE(error_of([&] { (void)read_map_set(dir.write("t.maps", data + "xx")); }).find("oversized"),
            std::string::npos);
}

TEST(MapSet, ChecksumAndCompressedDataCorruptionAreDetected) {
  TempDir dir;
  write_map_set(dir.file("ok.maps"), generate_map_set(MapKind::kD1, 2, 1));
  const std::string data = read_file(dir.file("ok.maps"));
  std::string bad = data;
  bad[12] = static_cast<char>(bad[12] ^ 0x01);  // the stored CRC
  EXPECT_NE(error_of([&] { (void)read_map_set(dir.write("c.maps", bad)); }).find("checksum mismatch"),
            std::string::npos);
  bad = data;
  bad[bad.size() / 2 + 16] = static_cast<char>(bad[bad.size() / 2 + 16] ^ 0x5A);  // inside the zlib stream
  const std::string msg = error_of([&] { (void)read_map_set(dir.write("z.maps", bad)); });
  EXPECT_TRUE(msg.find("corrupt") != std::string::npos || msg.find("checksum") != std::string::npos) << msg;
}

TEST(MapSet, MapsThatFailValidationAreNamedByIndex) {
  TempDir dir;
  // Start (1, 0) on the obstacle of cells [free, wall].
  std::string msg =
      error_of([&] { (void)read_map_set(dir.write("wall.maps", map_set_container(one_map_payload(0x02, 1)))); });
  EXPECT_NE(msg.find("wall.maps: map 0 ('tiny'): start (1, 0) is inside a wall"), std::string::npos) << msg;
  msg = error_of([&] { (void)read_map_set(dir.write("full.maps", map_set_container(one_map_payload(0x03, 0)))); });
  EXPECT_NE(msg.find("no free cell"), std::string::npos) << msg;
  msg =
      error_of([&] { (void)read_map_set(dir.write("wide.maps", map_set_container(one_map_payload(0x00, 0, 9000)))); });
  EXPECT_NE(msg.find("outside 1..4096"), std::string::npos) << msg;
}

TEST(MapSet, PayloadCutShortInsideAMapIsReported) {
  TempDir dir;
  std::vector<std::uint8_t> payload = one_map_payload(0x00, 0);
  payload.pop_back();  // lose the building bits
  const std::string msg = error_of([&] { (void)read_map_set(dir.write("short.maps", map_set_container(payload))); });
  EXPECT_NE(msg.find("data ends early in map 0"), std::string::npos) << msg;
}

TEST(MapSet, RandomlyCorruptedPayloadsThrowAndNeverCrash) {
  TempDir dir;
  write_map_set(dir.file("ok.maps"), generate_map_set(MapKind::kD2, 3, 1));
  const std::string file = read_file(dir.file("ok.maps"));
  std::uint64_t payload_size = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    payload_size |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(file[16 + i])) << (8 * i);
  }
  std::vector<std::uint8_t> payload(payload_size);
  uLongf len = static_cast<uLongf>(payload_size);
  ASSERT_EQ(uncompress(payload.data(), &len, reinterpret_cast<const Bytef*>(file.data() + 32), file.size() - 32), Z_OK);
  // Corruption behind a valid checksum reaches the parser itself: sizes, counts, strings, cells.
  std::uint64_t state = 12345;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<std::uint8_t> bad = payload;
    for (int k = 0; k < 1 + trial % 4; ++k) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const bool early = trial % 2 == 0;  // half the trials hit the header and first map record
      const std::size_t at =
          static_cast<std::size_t>((state >> 33) % (early ? std::min<std::size_t>(64, bad.size()) : bad.size()));
      bad[at] = static_cast<std::uint8_t>(state >> 13);
    }
    if (trial % 5 == 0) bad.resize(bad.size() - (state >> 40) % bad.size());
    const auto path = dir.write("fuzz.maps", map_set_container(bad));
    try {
      (void)read_map_set(path);
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("fuzz.maps"), std::string::npos) << e.what();
    }
  }
}

TEST(MapSet, WriterRefusesInvalidMaps) {
  TempDir dir;
  MapSet set;
  set.maps.push_back(testing::map_from_ascii({"S#"}));
  set.maps[0].start = Cell{1, 0};
  EXPECT_NE(error_of([&] { write_map_set(dir.file("x.maps"), set); }).find("map 0"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.maps")));
}

}  // namespace
}  // namespace surveyor::maps
