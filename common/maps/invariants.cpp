#include "common/maps/invariants.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::maps {

bool every_wall_seeable(const Map& map) {
  static constexpr int kDx[4] = {1, -1, 0, 0};
  static constexpr int kDy[4] = {0, 0, 1, -1};
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      if (!map.is_building(x, y) || !map.is_obstacle(x, y)) continue;
      bool seen = false;
      for (int k = 0; k < 4 && !seen; ++k) {
        const int nx = x + kDx[k];
        const int ny = y + kDy[k];
        seen = map.in_bounds(nx, ny) && !map.is_obstacle(nx, ny);
      }
      if (!seen) return false;
    }
  }
  return true;
}

std::string invariant_violation(const Map& map) {
  try {
    validate_map(map, map.name);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  if (!all_free_cells_reachable(map))
    return fmt::format("{}: some free cells are unreachable from the start", map.name);
  if (!every_wall_seeable(map)) return fmt::format("{}: a wall cell has no free 4-neighbour", map.name);
  return {};
}

}  // namespace surveyor::maps
