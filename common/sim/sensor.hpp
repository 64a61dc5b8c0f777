#pragma once
// The range sensor: `num_rays` rays at equal angles (16 at 22.5 degrees in the paper), each `range` cells
// long, cast from the centre of the agent's cell.
//
// Ray model: a ray exposes every cell whose interior it crosses, in order, up to and including the first
// obstacle (or the grid edge). Cells are unit squares; the ray is the exact segment from the agent cell's
// centre of length `range`; a cell counts when the ray enters it before travelling `range`. Where a ray
// passes exactly through a cell corner (the 45-degree rays do, at every cell) it goes straight into the
// diagonal cell: the two side cells only touch the ray at a point and are not crossed. With range 20 an
// axis ray crosses 20 cells and a diagonal ray 14 (it enters diagonal cell k at (k - 0.5) * sqrt(2)); a
// diagonal ray is what sees an inside wall corner, which no other ray can reach.
//
// The traversal is precomputed once per (num_rays, range) as cell offsets, so casting is a table walk.
#include <cstdint>
#include <vector>

namespace surveyor::sim {

struct SensorConfig {
  int num_rays = 16;  // equally spaced, the first pointing "right" (+x), counter-clockwise on screen
  int range = 20;     // ray length in cells
};

struct CellOffset {
  std::int16_t dx;
  std::int16_t dy;
};

class RayTable {
 public:
  // Throws std::invalid_argument for num_rays outside 1..360 or range outside 1..500.
  explicit RayTable(const SensorConfig& config);

  [[nodiscard]] int num_rays() const { return static_cast<int>(ray_begin_.size()) - 1; }
  [[nodiscard]] const SensorConfig& config() const { return config_; }
  // Offsets of ray r, nearest first.
  [[nodiscard]] const CellOffset* ray_begin(int r) const {
    return offsets_.data() + ray_begin_[static_cast<std::size_t>(r)];
  }
  [[nodiscard]] const CellOffset* ray_end(int r) const {
    return offsets_.data() + ray_begin_[static_cast<std::size_t>(r) + 1];
  }

 private:
  SensorConfig config_;
  std::vector<CellOffset> offsets_;       // all rays back to back
  std::vector<std::uint32_t> ray_begin_;  // [num_rays + 1] start index of each ray in offsets_
};

// Casts every ray from (x, y) over a width x height grid. `blocks(i)` says whether cell index i stops a
// ray; `visit(i)` is called for every crossed cell, the blocking one included. Cells outside the grid
// end the ray.
template <typename Blocks, typename Visit>
inline void cast_rays(const RayTable& table, int x, int y, int width, int height, Blocks&& blocks, Visit&& visit) {
  for (int r = 0; r < table.num_rays(); ++r) {
    for (const CellOffset* o = table.ray_begin(r); o != table.ray_end(r); ++o) {
      const int cx = x + o->dx;
      const int cy = y + o->dy;
      if (cx < 0 || cy < 0 || cx >= width || cy >= height) break;
      const int i = cy * width + cx;
      visit(i);
      if (blocks(i)) break;
    }
  }
}

}  // namespace surveyor::sim
