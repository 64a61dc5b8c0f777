#include "common/grid/map.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "common/grid/moves.hpp"

namespace surveyor {

int Map::building_cells() const {
  return static_cast<int>(std::count(building.begin(), building.end(), std::uint8_t{1}));
}

int Map::wall_cells() const {
  int walls = 0;
  for (std::size_t i = 0; i < obstacle.size(); ++i) walls += (obstacle[i] != 0 && building[i] != 0) ? 1 : 0;
  return walls;
}

void validate_map(const Map& map, std::string_view source) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(fmt::format("{}: {}", source, what)); };
  if (map.width <= 0 || map.height <= 0 || map.width > kMaxMapSide || map.height > kMaxMapSide) {
    fail(fmt::format("map size {}x{} is outside 1..{}", map.width, map.height, kMaxMapSide));
  }
  const auto n = static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height);
  if (map.obstacle.size() != n || map.building.size() != n) {
    fail(fmt::format("cell buffers have {}/{} entries, expected {}", map.obstacle.size(), map.building.size(), n));
  }
  bool any_free = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (map.obstacle[i] > 1 || map.building[i] > 1) fail(fmt::format("cell {} holds a value other than 0/1", i));
    if (map.building[i] == 0 && map.obstacle[i] == 0) {
      fail(fmt::format("cell ({}, {}) is free but outside the building", i % static_cast<std::size_t>(map.width),
                       i / static_cast<std::size_t>(map.width)));
    }
    any_free = any_free || map.obstacle[i] == 0;
  }
  if (!any_free) fail("map has no free cell");
  if (!map.in_bounds(map.start.x, map.start.y)) {
    fail(fmt::format("start ({}, {}) is outside the {}x{} grid", map.start.x, map.start.y, map.width, map.height));
  }
  if (map.is_obstacle(map.start.x, map.start.y)) {
    fail(fmt::format("start ({}, {}) is inside a wall", map.start.x, map.start.y));
  }
}

bool all_free_cells_reachable(const Map& map) {
  std::vector<std::uint8_t> seen(map.obstacle.size(), 0);
  std::vector<Cell> stack{map.start};
  seen[static_cast<std::size_t>(map.index(map.start.x, map.start.y))] = 1;
  std::size_t reached = 1;
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    for (int a = 0; a < kNumMoves; ++a) {
      const Cell n = move_target(c, a);
      if (!map.in_bounds(n.x, n.y)) continue;
      const auto ni = static_cast<std::size_t>(map.index(n.x, n.y));
      if (seen[ni] || !move_allowed(map.obstacle.data(), map.width, map.height, c, a)) continue;
      seen[ni] = 1;
      ++reached;
      stack.push_back(n);
    }
  }
  const auto free_cells =
      static_cast<std::size_t>(std::count(map.obstacle.begin(), map.obstacle.end(), std::uint8_t{0}));
  return reached == free_cells;
}

}  // namespace surveyor
