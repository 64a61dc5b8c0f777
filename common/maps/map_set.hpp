#pragma once
// A map set: many buildings (each with its start cell) in one compact file, plus where they came from so
// evaluation can check that its maps were never trained on (see the seed policy in docs/DATA.md).
//
// File layout (version 1, all integers little-endian):
//   header (32 bytes): magic "SVYMAPS\0" | u32 version | u32 CRC-32 of the payload |
//                      u64 payload bytes | u64 compressed bytes
//   zlib stream of the payload:
//     str16 kind ("d1", "d2", "imported") | u64 seed | str32 source | u32 map count |
//     per map: str16 name | u16 width | u16 height | u16 start x | u16 start y |
//              obstacle bits | building bits   (row-major, bit i of the map in byte i/8 at bit i%8)
// A 62 x 64 D1 map costs about 105 bytes after compression (50,000 maps: 5.2 MB).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/grid/map.hpp"

namespace surveyor::maps {

inline constexpr std::uint32_t kMapSetVersion = 1;

struct MapSet {
  std::string kind = "imported";  // "d1" / "d2" for generated sets, "imported" otherwise
  std::uint64_t seed = 0;         // generator seed; 0 for imported sets
  std::string source;             // "generated", or the imported files (and format), separated by "; "
  std::vector<Map> maps;

  [[nodiscard]] bool generated() const { return kind != "imported"; }
};

// Throws std::runtime_error naming `path` (and the map index) for a missing or unreadable file, bad magic,
// unknown version, truncation, a checksum mismatch, corrupt compressed data, implausible counts or sizes,
// or a map that fails validate_map.
[[nodiscard]] MapSet read_map_set(const std::filesystem::path& path);
// read_map_set for a consumer that needs at least one map (training, evaluation, tuning): an empty set
// throws std::runtime_error naming the file.
[[nodiscard]] MapSet read_nonempty_map_set(const std::filesystem::path& path);
// How a run records what it trained on (checkpoints, logs): "d1_train.mapset (kind d1, seed 1, 2000 maps)",
// or "(imported, N maps)"; train --local and launch label the same file the same way.
[[nodiscard]] std::string describe_map_set(const std::filesystem::path& path, const MapSet& set);
// The same checks on a whole file already in memory; errors name `source`.
[[nodiscard]] MapSet parse_map_set(std::span<const std::uint8_t> file, const std::string& source);

// Validates every map first (throws naming the map), then writes with write_file_atomically.
void write_map_set(const std::filesystem::path& path, const MapSet& set);
// The file's bytes, as write_map_set writes them; errors name `source`.
[[nodiscard]] std::vector<std::uint8_t> encode_map_set(const MapSet& set, const std::string& source);

}  // namespace surveyor::maps
