#include "common/maps/canvas.hpp"

#include <utility>

namespace surveyor::maps::detail {
namespace {

// Cell (x, y) of position t along a line at `pos`.
std::pair<int, int> line_cell(Line line, int pos, int t) {
  return line == Line::kRow ? std::pair{t, pos} : std::pair{pos, t};
}

}  // namespace

Canvas::Canvas(int width, int height)
    : width_(width),
      height_(height),
      obstacle_(static_cast<std::size_t>(width * height), 1),
      building_(static_cast<std::size_t>(width * height), 0) {}

void Canvas::add_building(const Rect& r) {
  for (int y = r.y0; y <= r.y1; ++y) {
    for (int x = r.x0; x <= r.x1; ++x) {
      if (!inside(x, y)) continue;
      const std::size_t i = at(x, y);
      if (building_[i] == 0) ++building_count_;
      if (building_[i] != 0 && obstacle_[i] != 0) --walls_;
      building_[i] = 1;
      obstacle_[i] = 0;
    }
  }
}

int Canvas::draw_wall(Line line, int pos, int from, int to) {
  int drawn = 0;
  for (int t = from; t <= to; ++t) {
    const auto [x, y] = line_cell(line, pos, t);
    if (!is_building(x, y) || !is_free(x, y)) continue;
    obstacle_[at(x, y)] = 1;
    ++drawn;
  }
  walls_ += drawn;
  return drawn;
}

void Canvas::clear_wall(Line line, int pos, int from, int to) {
  for (int t = from; t <= to; ++t) {
    const auto [x, y] = line_cell(line, pos, t);
    if (!is_building(x, y) || is_free(x, y)) continue;
    obstacle_[at(x, y)] = 0;
    --walls_;
  }
}

bool Canvas::line_cell_free(Line line, int pos, int t) const {
  const auto [x, y] = line_cell(line, pos, t);
  return is_free(x, y);
}

bool Canvas::cut_door(Line line, int pos, int from, int to, int door_width, Rng& rng) {
  // A position can hold a door cell when it is a wall with free cells on both sides of the line.
  auto doorable = [&](int t) {
    const auto [x, y] = line_cell(line, pos, t);
    if (!is_building(x, y) || is_free(x, y)) return false;
    return line_cell_free(line, pos - 1, t) && line_cell_free(line, pos + 1, t);
  };
  // Candidate first cells: the whole door plus one cell of margin on each side must be doorable.
  std::vector<int> starts;
  int run_begin = from;
  for (int t = from; t <= to + 1; ++t) {
    if (t <= to && doorable(t)) continue;
    // The run [run_begin, t - 1] is doorable; keep one cell of margin at each end.
    for (int s = run_begin + 1; s + door_width - 1 <= t - 2; ++s) starts.push_back(s);
    run_begin = t + 1;
  }
  if (starts.empty()) return false;
  const int s = starts[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(starts.size()) - 1))];
  for (int t = s; t < s + door_width; ++t) {
    const auto [x, y] = line_cell(line, pos, t);
    obstacle_[at(x, y)] = 0;
    --walls_;
  }
  return true;
}

bool Canvas::line_ends_on_walls(Line line, int pos, int from, int to) const {
  // Runs inside [from, to] are broken only by obstacles, so only the two outer ends can meet free space.
  const bool first_open = line_cell_free(line, pos, from) && line_cell_free(line, pos, from - 1);
  const bool last_open = line_cell_free(line, pos, to) && line_cell_free(line, pos, to + 1);
  return !first_open && !last_open;
}

Map Canvas::to_map(std::string name, Rng& rng) const {
  Map map;
  map.name = std::move(name);
  map.width = width_;
  map.height = height_;
  map.obstacle = obstacle_;
  map.building = building_;
  std::vector<int> free_cells;
  for (int i = 0; i < width_ * height_; ++i) {
    if (obstacle_[static_cast<std::size_t>(i)] == 0) free_cells.push_back(i);
  }
  if (!free_cells.empty()) {
    const int i = free_cells[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(free_cells.size()) - 1))];
    map.start = Cell{i % width_, i / width_};
  }
  return map;
}

}  // namespace surveyor::maps::detail
