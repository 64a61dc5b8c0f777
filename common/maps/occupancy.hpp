#pragma once
// Turning an external picture of a building into a Map (shared by every importer). Sources say which
// cells are free, which are walls and which are outside; none of them guarantees our invariants, so:
//  - the building is the free region reachable from the start under the move rule, plus the wall cells
//    4-adjacent to it (walls the range sensor can see);
//  - free cells the agent cannot reach and walls no free cell touches become outside cells;
//  - without a given start, the start is the free cell nearest the centroid of the largest reachable
//    free region (logged).
// Bad input (no free cell, a start outside the grid or inside a wall) throws naming the source.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/grid/map.hpp"

namespace surveyor::maps {

enum class CellClass : std::uint8_t { kFree, kWall, kOutside };

struct Occupancy {
  int width = 0;
  int height = 0;
  std::vector<CellClass> cells;  // [height * width], row-major
  std::optional<Cell> start;     // when the source names one
};

[[nodiscard]] Map building_from_occupancy(const Occupancy& occupancy, std::string name, const std::string& source);

}  // namespace surveyor::maps
