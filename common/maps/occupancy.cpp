#include "common/maps/occupancy.hpp"

#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/grid/moves.hpp"

namespace surveyor::maps {
namespace {

// Labels the move-rule components of the free cells; returns one label per cell (-1 for non-free).
std::vector<int> free_components(const std::vector<std::uint8_t>& obstacle, int width, int height, int& count) {
  std::vector<int> label(obstacle.size(), -1);
  count = 0;
  std::vector<Cell> stack;
  for (int i = 0; i < width * height; ++i) {
    if (obstacle[static_cast<std::size_t>(i)] != 0 || label[static_cast<std::size_t>(i)] >= 0) continue;
    label[static_cast<std::size_t>(i)] = count;
    stack.push_back(Cell{i % width, i / width});
    while (!stack.empty()) {
      const Cell c = stack.back();
      stack.pop_back();
      for (int a = 0; a < kNumMoves; ++a) {
        if (!move_allowed(obstacle.data(), width, height, c, a)) continue;
        const Cell n = move_target(c, a);
        auto& l = label[static_cast<std::size_t>(n.y * width + n.x)];
        if (l >= 0) continue;
        l = count;
        stack.push_back(n);
      }
    }
    ++count;
  }
  return label;
}

// The free cell of the largest component nearest that component's centroid (first in row order on ties).
Cell default_start(const std::vector<int>& label, int count, int width) {
  std::vector<long long> size(static_cast<std::size_t>(count), 0), sx(size), sy(size);
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] < 0) continue;
    const auto l = static_cast<std::size_t>(label[i]);
    ++size[l];
    sx[l] += static_cast<long long>(i) % width;
    sy[l] += static_cast<long long>(i) / width;
  }
  std::size_t best = 0;
  for (std::size_t l = 1; l < size.size(); ++l) best = size[l] > size[best] ? l : best;
  const double cx = static_cast<double>(sx[best]) / static_cast<double>(size[best]);
  const double cy = static_cast<double>(sy[best]) / static_cast<double>(size[best]);
  Cell start;
  double nearest = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] != static_cast<int>(best)) continue;
    const auto x = static_cast<int>(i % static_cast<std::size_t>(width));
    const auto y = static_cast<int>(i / static_cast<std::size_t>(width));  // the row: integer division
    const double dx = x - cx;
    const double dy = y - cy;
    if (dx * dx + dy * dy < nearest) {
      nearest = dx * dx + dy * dy;
      start = Cell{x, y};
    }
  }
  return start;
}

}  // namespace

Map building_from_occupancy(const Occupancy& occ, std::string name, const std::string& source) {
  if (occ.width < 1 || occ.height < 1 || occ.width > kMaxMapSide || occ.height > kMaxMapSide) {
    throw std::runtime_error(
        fmt::format("{}: map size {}x{} is outside 1..{}", source, occ.width, occ.height, kMaxMapSide));
  }
  const auto n = static_cast<std::size_t>(occ.width) * static_cast<std::size_t>(occ.height);
  if (occ.cells.size() != n) throw std::logic_error("building_from_occupancy: cell count does not match the size");
  std::vector<std::uint8_t> obstacle(n, 1);
  for (std::size_t i = 0; i < n; ++i) obstacle[i] = occ.cells[i] == CellClass::kFree ? 0 : 1;
  int count = 0;
  const std::vector<int> label = free_components(obstacle, occ.width, occ.height, count);
  if (count == 0) throw std::runtime_error(fmt::format("{}: map has no free cell", source));

  Cell start;
  if (occ.start) {
    start = *occ.start;
    if (start.x < 0 || start.y < 0 || start.x >= occ.width || start.y >= occ.height) {
      throw std::runtime_error(
          fmt::format("{}: start ({}, {}) is outside the {}x{} grid", source, start.x, start.y, occ.width, occ.height));
    }
    const CellClass c = occ.cells[static_cast<std::size_t>(start.y * occ.width + start.x)];
    if (c != CellClass::kFree) {
      throw std::runtime_error(fmt::format("{}: start ({}, {}) is {}", source, start.x, start.y,
                                           c == CellClass::kWall ? "inside a wall" : "outside the building"));
    }
  } else {
    start = default_start(label, count, occ.width);
    spdlog::info("{}: no start given; using ({}, {}), the free cell nearest the centre of the largest free region",
                 source, start.x, start.y);
  }

  Map map;
  map.name = std::move(name);
  map.width = occ.width;
  map.height = occ.height;
  map.start = start;
  map.obstacle.assign(n, 1);
  map.building.assign(n, 0);
  const int keep = label[static_cast<std::size_t>(start.y * occ.width + start.x)];
  int dropped_free = 0;
  int dropped_walls = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (label[i] == keep) {
      map.obstacle[i] = 0;
      map.building[i] = 1;
    } else if (label[i] >= 0) {
      ++dropped_free;
    }
  }
  for (int y = 0; y < occ.height; ++y) {
    for (int x = 0; x < occ.width; ++x) {
      const auto i = static_cast<std::size_t>(y * occ.width + x);
      if (occ.cells[i] != CellClass::kWall) continue;
      const bool seen = (x > 0 && label[i - 1] == keep) || (x + 1 < occ.width && label[i + 1] == keep) ||
                        (y > 0 && label[i - static_cast<std::size_t>(occ.width)] == keep) ||
                        (y + 1 < occ.height && label[i + static_cast<std::size_t>(occ.width)] == keep);
      if (seen) {
        map.building[i] = 1;
      } else {
        ++dropped_walls;
      }
    }
  }
  if (dropped_free > 0) {
    spdlog::info("{}: {} free cells unreachable from the start are treated as outside", source, dropped_free);
  }
  spdlog::debug("{}: {} wall cells touching no reachable free cell are treated as outside", source, dropped_walls);
  validate_map(map, source);
  return map;
}

}  // namespace surveyor::maps
