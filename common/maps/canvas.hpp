#pragma once
// Drawing surface shared by the map generators (internal to common/maps). Buildings are drawn the way an
// architect sketches them: mark the outline as free building cells, draw straight one-cell walls across
// rooms, then cut doors into the walls. The canvas starts as "outside" (obstacle, not building).
#include <cstdint>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/maps/rng.hpp"

namespace surveyor::maps::detail {

// An inclusive cell rectangle [x0, x1] x [y0, y1].
struct Rect {
  int x0 = 0;
  int y0 = 0;
  int x1 = -1;
  int y1 = -1;
  [[nodiscard]] int width() const { return x1 - x0 + 1; }
  [[nodiscard]] int height() const { return y1 - y0 + 1; }
};

// Orientation of a straight wall line: kRow is a horizontal wall at a fixed y spanning x in [from, to];
// kColumn is a vertical wall at a fixed x spanning y in [from, to].
enum class Line { kRow, kColumn };

class Canvas {
 public:
  Canvas(int width, int height);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  [[nodiscard]] bool is_building(int x, int y) const { return inside(x, y) && building_[at(x, y)] != 0; }
  [[nodiscard]] bool is_free(int x, int y) const { return inside(x, y) && obstacle_[at(x, y)] == 0; }
  [[nodiscard]] int wall_cells() const { return walls_; }
  [[nodiscard]] int building_cells() const { return building_count_; }

  // Marks every cell of `r` as a free building cell.
  void add_building(const Rect& r);

  // Turns the free building cells of the line into walls; returns how many cells became walls.
  int draw_wall(Line line, int pos, int from, int to);

  // Turns the building walls of the line back into free cells (undoes a draw_wall).
  void clear_wall(Line line, int pos, int from, int to);

  // Cuts a door of `door_width` cells into the wall line. A door only goes where every door cell has free
  // cells on both sides and one wall cell of margin at each end, so it never opens a wall junction and
  // always joins the two rooms it separates. Returns false (and changes nothing) when no place fits.
  bool cut_door(Line line, int pos, int from, int to, int door_width, Rng& rng);

  // True when the cell just past each end of every wall run that a line at `pos` would create is an
  // obstacle: the new wall then meets walls (T-junctions), not the middle of an existing door.
  [[nodiscard]] bool line_ends_on_walls(Line line, int pos, int from, int to) const;

  // The finished map with a uniformly drawn free start cell.
  [[nodiscard]] Map to_map(std::string name, Rng& rng) const;

 private:
  [[nodiscard]] std::size_t at(int x, int y) const { return static_cast<std::size_t>(y * width_ + x); }
  [[nodiscard]] bool line_cell_free(Line line, int pos, int t) const;

  int width_;
  int height_;
  std::vector<std::uint8_t> obstacle_;  // [height * width], 1 = obstacle
  std::vector<std::uint8_t> building_;  // [height * width], 1 = inside the building
  int walls_ = 0;
  int building_count_ = 0;
};

}  // namespace surveyor::maps::detail
