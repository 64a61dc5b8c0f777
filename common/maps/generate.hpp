#pragma once
// Seeded, reproducible building generators for the paper's two training sets (see docs/DATA.md):
//  - D1: 60 x 62 rectangular buildings of rooms and corridors with similar topology, 7.3% (0.4%) walls;
//  - D2: diverse rectilinear outlines (rectangle, L, T, U, ...), 2,140 (1,100) cells, 3.9% (2.0%) walls.
// Map `index` of (kind, seed) is the same map whatever the count asked for and on every platform: each map
// draws from its own splitmix64 stream derived from (kind, seed, index).
#include <cstdint>
#include <string>
#include <string_view>

#include "common/grid/map.hpp"
#include "common/maps/map_set.hpp"

namespace surveyor::maps {

enum class MapKind { kD1, kD2 };

// "d1" / "d2" (case-insensitive); throws std::invalid_argument naming the bad value.
[[nodiscard]] MapKind parse_map_kind(std::string_view text);
[[nodiscard]] std::string_view map_kind_name(MapKind kind);

// The map's name is "<kind>-s<seed>-<index, 5 digits>". Every generated map passes invariant_violation.
[[nodiscard]] Map generate_map(MapKind kind, std::uint64_t seed, int index);

// Maps 0 .. count-1 of (kind, seed); `count` must be positive.
[[nodiscard]] MapSet generate_map_set(MapKind kind, int count, std::uint64_t seed);

}  // namespace surveyor::maps
