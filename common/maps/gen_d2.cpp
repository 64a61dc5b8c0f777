// D2: the paper's "diverse" set, modelled on HouseExpo. The outline is a union of axis-aligned rectangles
// (a main block with 0-3 wings: rectangle, L, T, U, Z, cross or a free union), scaled to a lognormal
// building size with the paper's mean 2,140 and std 1,100 cells. Rooms come from binary space partitioning
// (largest room first, along its longer side), sometimes around a corridor, until a per-map interior-wall
// budget drawn around the paper's 3.9% (2.0%) is spent. Every wall run gets a door, so all rooms connect.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "common/maps/canvas.hpp"
#include "common/maps/generators.hpp"

namespace surveyor::maps::detail {
namespace {

constexpr double kSizeMean = 2140.0;
constexpr double kSizeStd = 1100.0;
constexpr double kMinSize = 400.0;  // below this a building is a cupboard
constexpr double kMaxSize = 9000.0;
constexpr double kWallFractionMean = 0.039;
constexpr double kWallFractionStd = 0.021;
constexpr int kMinWing = 4;  // cells; thinner wings are dropped
constexpr int kMinRoom = 5;  // free cells on each side of a partition
constexpr int kMinRun = 4;   // shorter wall runs (in notches of the outline) are left open

struct Box {  // a rectangle in building-relative units before scaling
  double x0, y0, x1, y1;
};

// A lognormal draw with the given mean and standard deviation.
double lognormal(Rng& rng, double mean, double std) {
  const double sigma2 = std::log(1.0 + (std / mean) * (std / mean));
  return std::exp(std::log(mean) - sigma2 / 2.0 + std::sqrt(sigma2) * rng.normal());
}

double uniform(Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform01(); }

// A wing on edge `edge` (0 top, 1 bottom, 2 left, 3 right) of `main`; `where` in [0, 1] slides it along
// the edge (0 flush with the first corner, 1 with the second, 0.5 centred).
Box wing(const Box& main, int edge, double along_fraction, double where, double depth_fraction) {
  const bool horizontal_edge = edge < 2;
  const double edge_len = horizontal_edge ? main.x1 - main.x0 : main.y1 - main.y0;
  const double other_len = horizontal_edge ? main.y1 - main.y0 : main.x1 - main.x0;
  const double len = along_fraction * edge_len;
  const double depth = depth_fraction * std::min(edge_len, other_len);  // long thin wings look like no house
  const double a0 = (horizontal_edge ? main.x0 : main.y0) + where * (edge_len - len);
  switch (edge) {
    case 0: return Box{a0, main.y0 - depth, a0 + len, main.y0};
    case 1: return Box{a0, main.y1, a0 + len, main.y1 + depth};
    case 2: return Box{main.x0 - depth, a0, main.x0, a0 + len};
    default: return Box{main.x1, a0, main.x1 + depth, a0 + len};
  }
}

// The outline in relative units: a main block plus non-overlapping wings on its edges.
std::vector<Box> random_outline(Rng& rng) {
  const double aspect = uniform(rng, 0.5, 1.0);
  const Box main = rng.chance(0.5) ? Box{0, 0, 1, aspect} : Box{0, 0, aspect, 1};
  std::vector<Box> boxes{main};
  const double style = rng.uniform01();
  const int edge = rng.uniform(0, 3);
  auto depth = [&] { return uniform(rng, 0.3, 0.8); };
  if (style < 0.28) {
    // rectangle: convex
  } else if (style < 0.50) {  // L
    boxes.push_back(wing(main, edge, uniform(rng, 0.35, 0.65), rng.chance(0.5) ? 0.0 : 1.0, depth()));
  } else if (style < 0.63) {  // T
    boxes.push_back(wing(main, edge, uniform(rng, 0.3, 0.6), 0.5, depth()));
  } else if (style < 0.76) {  // U: two wings flush with both corners of one edge
    const double f = uniform(rng, 0.25, 0.4);
    const double d = depth();
    boxes.push_back(wing(main, edge, f, 0.0, d));
    boxes.push_back(wing(main, edge, f, 1.0, d));
  } else if (style < 0.84) {  // Z: wings on opposite edges at opposite corners
    const int opposite = edge ^ 1;
    boxes.push_back(wing(main, edge, uniform(rng, 0.3, 0.6), 0.0, depth()));
    boxes.push_back(wing(main, opposite, uniform(rng, 0.3, 0.6), 1.0, depth()));
  } else if (style < 0.90) {  // cross: centred wings on three or four edges
    const int skip = rng.chance(0.5) ? rng.uniform(0, 3) : -1;
    for (int e = 0; e < 4; ++e) {
      if (e != skip) boxes.push_back(wing(main, e, uniform(rng, 0.3, 0.5), 0.5, uniform(rng, 0.2, 0.45)));
    }
  } else {  // free union: one wing on each of two or three distinct edges, anywhere along them
    std::vector<int> edges{0, 1, 2, 3};
    shuffle(edges, rng);
    const int n = rng.uniform(2, 3);
    for (int k = 0; k < n; ++k) {
      boxes.push_back(wing(main, edges[static_cast<std::size_t>(k)], uniform(rng, 0.25, 0.6), rng.uniform01(),
                           uniform(rng, 0.25, 0.7)));
    }
  }
  return boxes;
}

// Scales the outline to `size` cells and draws it with a one-cell outside ring.
Canvas draw_outline(const std::vector<Box>& boxes, double size) {
  double area = 0.0;
  for (const Box& b : boxes) area += (b.x1 - b.x0) * (b.y1 - b.y0);
  const double s = std::sqrt(size / area);
  std::vector<Rect> rects;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    const Rect r{static_cast<int>(std::lround(b.x0 * s)), static_cast<int>(std::lround(b.y0 * s)),
                 static_cast<int>(std::lround(b.x1 * s)) - 1, static_cast<int>(std::lround(b.y1 * s)) - 1};
    if (i > 0 && (r.width() < kMinWing || r.height() < kMinWing)) continue;
    rects.push_back(r);
  }
  int min_x = rects[0].x0, min_y = rects[0].y0, max_x = rects[0].x1, max_y = rects[0].y1;
  for (const Rect& r : rects) {
    min_x = std::min(min_x, r.x0);
    min_y = std::min(min_y, r.y0);
    max_x = std::max(max_x, r.x1);
    max_y = std::max(max_y, r.y1);
  }
  Canvas canvas(max_x - min_x + 3, max_y - min_y + 3);
  for (const Rect& r : rects)
    canvas.add_building(Rect{r.x0 - min_x + 1, r.y0 - min_y + 1, r.x1 - min_x + 1, r.y1 - min_y + 1});
  return canvas;
}

int free_cells_in(const Canvas& canvas, const Rect& r) {
  int n = 0;
  for (int y = r.y0; y <= r.y1; ++y) {
    for (int x = r.x0; x <= r.x1; ++x) n += canvas.is_building(x, y) && canvas.is_free(x, y) ? 1 : 0;
  }
  return n;
}

// Draws a partition at `pos` across region `r`: one wall per run of free building cells, each with a door
// (sometimes a wide opening). Runs too short for a door stay open. Returns the wall cells added.
int partition(Canvas& canvas, const Rect& r, Line line, int pos, Rng& rng) {
  const int from = line == Line::kColumn ? r.y0 : r.x0;
  const int to = line == Line::kColumn ? r.y1 : r.x1;
  auto open = [&](int t) {
    const int x = line == Line::kColumn ? pos : t;
    const int y = line == Line::kColumn ? t : pos;
    return canvas.is_building(x, y) && canvas.is_free(x, y);
  };
  const int before = canvas.wall_cells();
  for (int t = from; t <= to;) {
    if (!open(t)) {
      ++t;
      continue;
    }
    int end = t;
    while (end + 1 <= to && open(end + 1)) ++end;
    const int len = end - t + 1;
    if (len >= kMinRun + 2) {
      canvas.draw_wall(line, pos, t, end);
      const int door = rng.chance(0.15) ? rng.uniform(4, std::max(4, std::min(8, len - 4))) : rng.uniform(2, 4);
      if (!canvas.cut_door(line, pos, t, end, door, rng) && !canvas.cut_door(line, pos, t, end, 2, rng)) {
        canvas.clear_wall(line, pos, t, end);
      }
    }
    t = end + 1;
  }
  return canvas.wall_cells() - before;
}

// Splits `r` across its longer side (sometimes the other) at a position whose wall ends meet walls.
// Returns false when the region is too small.
bool split(Canvas& canvas, std::vector<Rect>& regions, std::size_t index, Rng& rng) {
  const Rect r = regions[index];
  bool columns = r.width() >= r.height();
  if (rng.chance(0.2)) columns = !columns;
  for (int attempt = 0; attempt < 2; ++attempt, columns = !columns) {
    const int lo = (columns ? r.x0 : r.y0) + kMinRoom;
    const int hi = (columns ? r.x1 : r.y1) - kMinRoom;
    if (hi < lo) continue;
    const Line line = columns ? Line::kColumn : Line::kRow;
    const int from = columns ? r.y0 : r.x0;
    const int to = columns ? r.y1 : r.x1;
    for (int tries = 0; tries < 6; ++tries) {
      const int pos = lo + static_cast<int>(std::lround((hi - lo) * uniform(rng, 0.2, 0.8)));
      if (!canvas.line_ends_on_walls(line, pos, from, to)) continue;
      partition(canvas, r, line, pos, rng);
      regions[index] = columns ? Rect{r.x0, r.y0, pos - 1, r.y1} : Rect{r.x0, r.y0, r.x1, pos - 1};
      regions.push_back(columns ? Rect{pos + 1, r.y0, r.x1, r.y1} : Rect{r.x0, pos + 1, r.x1, r.y1});
      return true;
    }
  }
  return false;
}

// Splits the largest room while that brings the wall count closer to the budget.
void spend_budget(Canvas& canvas, std::vector<Rect>& regions, int budget, Rng& rng) {
  for (;;) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < regions.size(); ++i) {
      if (free_cells_in(canvas, regions[i]) > free_cells_in(canvas, regions[best])) best = i;
    }
    const Rect r = regions[best];
    const int estimate = std::min(r.width(), r.height()) - 3;
    if (std::abs(canvas.wall_cells() + estimate - budget) >= std::abs(canvas.wall_cells() - budget)) return;
    if (!split(canvas, regions, best, rng)) return;
  }
}

}  // namespace

Map generate_d2(Rng& rng, std::string name) {
  const double size = std::clamp(lognormal(rng, kSizeMean, kSizeStd), kMinSize, kMaxSize);
  Canvas canvas = draw_outline(random_outline(rng), size);
  const int budget =
      static_cast<int>(std::lround(canvas.building_cells() * lognormal(rng, kWallFractionMean, kWallFractionStd)));
  std::vector<Rect> regions{Rect{1, 1, canvas.width() - 2, canvas.height() - 2}};

  // Corridor plans: two parallel walls along the longer side, doors from the rooms on both sides.
  const Rect all = regions[0];
  const bool columns = all.height() >= all.width();  // a vertical corridor in a tall building
  const int length = columns ? all.height() : all.width();
  const int breadth = columns ? all.width() : all.height();
  if (breadth >= 2 * kMinRoom + 6 && budget >= 2 * length && rng.chance(0.6)) {
    const int corridor = rng.uniform(2, 3);
    const int a = (columns ? all.x0 : all.y0) + kMinRoom + rng.uniform(0, breadth - 2 * kMinRoom - corridor - 2);
    const int b = a + corridor + 1;
    const Line line = columns ? Line::kColumn : Line::kRow;
    partition(canvas, all, line, a, rng);
    partition(canvas, all, line, b, rng);
    regions = columns ? std::vector<Rect>{{all.x0, all.y0, a - 1, all.y1}, {b + 1, all.y0, all.x1, all.y1}}
                      : std::vector<Rect>{{all.x0, all.y0, all.x1, a - 1}, {all.x0, b + 1, all.x1, all.y1}};
    spend_budget(canvas, regions, budget, rng);
    // Every room beside the corridor gets its own door onto it.
    for (const Rect& r : regions) {
      const int from = columns ? r.y0 : r.x0;
      const int to = columns ? r.y1 : r.x1;
      if ((columns ? r.x1 : r.y1) + 1 == a) canvas.cut_door(line, a, from, to, rng.uniform(2, 3), rng);
      if ((columns ? r.x0 : r.y0) - 1 == b) canvas.cut_door(line, b, from, to, rng.uniform(2, 3), rng);
    }
    return canvas.to_map(std::move(name), rng);
  }

  spend_budget(canvas, regions, budget, rng);
  return canvas.to_map(std::move(name), rng);
}

}  // namespace surveyor::maps::detail
