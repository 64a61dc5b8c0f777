#pragma once
// The ground-truth building: an occupancy grid plus the mask of cells inside the known outer boundary.
//
// Conventions used everywhere in Surveyor:
//  - cells are addressed (x, y) with x the column and y the row; storage is row-major, index y * width + x;
//  - `obstacle[i]` is 1 for an obstacle cell, 0 for free space;
//  - `building[i]` is 1 for cells inside the building's outer boundary. Only building cells count towards
//    exposure. Every cell outside the building is an obstacle (the outer boundary is known a priori).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace surveyor {

struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

struct Map {
  std::string name;                    // free-form label, e.g. "d1-seed7-00042" or the source file
  int width = 0;                       // columns
  int height = 0;                      // rows
  std::vector<std::uint8_t> obstacle;  // [height * width], 1 = obstacle
  std::vector<std::uint8_t> building;  // [height * width], 1 = inside the outer boundary
  Cell start;                          // the agent's start cell (free, inside the building)

  [[nodiscard]] int index(int x, int y) const { return y * width + x; }
  [[nodiscard]] bool in_bounds(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  [[nodiscard]] bool is_obstacle(int x, int y) const { return obstacle[static_cast<std::size_t>(index(x, y))] != 0; }
  [[nodiscard]] bool is_building(int x, int y) const { return building[static_cast<std::size_t>(index(x, y))] != 0; }
  [[nodiscard]] int cell_count() const { return width * height; }
  [[nodiscard]] int building_cells() const;
  [[nodiscard]] int wall_cells() const;  // obstacle cells inside the building
};

// Largest side accepted from any source; keeps a corrupt header from asking for gigabytes.
inline constexpr int kMaxMapSide = 4096;

// Throws std::runtime_error naming `source` and the first problem found: bad dimensions, mismatched
// buffer sizes, values other than 0/1, a non-building cell that is not an obstacle, no free cell, or a
// start cell that is out of bounds, inside a wall or outside the building.
void validate_map(const Map& map, std::string_view source);

// True when every free building cell is 8-connected (under the simulator's move rule) to the start.
[[nodiscard]] bool all_free_cells_reachable(const Map& map);

}  // namespace surveyor
