// D1: the paper's "similar topology" set. Every building is the same 60 x 62 rectangle with the same plan
// (a corridor from wall to wall, a row of rooms on each side, each room opening onto the corridor); what
// varies is the corridor's orientation, width and position, the room widths, which rooms are split into a
// front and a back room, the doors and the start. The interior-wall budget is drawn per map from the
// paper's 7.3% (0.4%) so the statistic is a design input rather than an accident of the parameters.
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "common/maps/canvas.hpp"
#include "common/maps/generators.hpp"

namespace surveyor::maps::detail {
namespace {

constexpr int kInteriorWidth = 60;   // building columns
constexpr int kInteriorHeight = 62;  // building rows
constexpr int kMinRoomWidth = 8;     // free cells along the corridor
constexpr int kMinRoomDepth = 6;     // free cells across, for each part of a split room
constexpr double kWallFractionMean = 0.073;
constexpr double kWallFractionStd = 0.004;  // the paper's 0.4%

struct Room {
  int u0, u1;  // along the corridor, inclusive
  int v0, v1;  // across the corridor, inclusive
};

// n widths of at least kMinRoomWidth summing to `total`, cut at sorted uniform points.
std::vector<int> random_widths(int n, int total, Rng& rng) {
  const int extra = total - n * kMinRoomWidth;
  std::vector<int> cuts;
  cuts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n - 1; ++i) cuts.push_back(rng.uniform(0, extra));
  std::sort(cuts.begin(), cuts.end());
  cuts.push_back(extra);
  std::vector<int> widths;
  int previous = 0;
  for (const int c : cuts) {
    widths.push_back(kMinRoomWidth + c - previous);
    previous = c;
  }
  return widths;
}

}  // namespace

Map generate_d1(Rng& rng, std::string name) {
  Canvas canvas(kInteriorWidth + 2, kInteriorHeight + 2);
  canvas.add_building(Rect{1, 1, kInteriorWidth, kInteriorHeight});

  // Work in corridor coordinates: u runs along the corridor, v across it; both start at 1 like x and y.
  const bool horizontal = rng.chance(0.5);
  const Line along = horizontal ? Line::kRow : Line::kColumn;   // walls parallel to the corridor
  const Line across = horizontal ? Line::kColumn : Line::kRow;  // walls between neighbouring rooms
  const int lu = horizontal ? kInteriorWidth : kInteriorHeight;
  const int lv = horizontal ? kInteriorHeight : kInteriorWidth;

  const int corridor_width = rng.uniform(3, 5);
  const int side_total = lv - corridor_width - 2;  // free depth left for both room rows
  const int depth_a = rng.uniform(side_total / 2 - 6, side_total / 2 + 6);
  const int wall_a = 1 + depth_a;
  const int wall_b = wall_a + corridor_width + 1;
  canvas.draw_wall(along, wall_a, 1, lu);
  canvas.draw_wall(along, wall_b, 1, lu);

  struct Side {
    int v0, v1, corridor_wall;
  };
  const Side sides[2] = {{1, wall_a - 1, wall_a}, {wall_b + 1, lv, wall_b}};
  std::vector<Room> rooms;
  for (const Side& side : sides) {
    const int n = rng.chance(0.35) ? 3 : 4;
    const std::vector<int> widths = random_widths(n, lu - (n - 1), rng);
    int u = 1;
    for (int k = 0; k < n; ++k) {
      const Room room{u, u + widths[static_cast<std::size_t>(k)] - 1, side.v0, side.v1};
      rooms.push_back(room);
      u = room.u1 + 1;
      if (k + 1 < n) {
        canvas.draw_wall(across, u, side.v0, side.v1);
        ++u;
      }
    }
    for (std::size_t k = rooms.size() - static_cast<std::size_t>(n); k < rooms.size(); ++k) {
      canvas.cut_door(along, side.corridor_wall, rooms[k].u0, rooms[k].u1, rng.uniform(2, 4), rng);
      // Neighbouring rooms are sometimes joined directly, which gives the agent loops.
      if (k + 1 < rooms.size() && rooms[k + 1].v0 == rooms[k].v0 && rng.chance(0.3)) {
        canvas.cut_door(across, rooms[k].u1 + 1, side.v0, side.v1, rng.uniform(2, 4), rng);
      }
    }
  }

  // Spend the rest of the wall budget on front/back splits, each taking the budget closer to its target.
  const int budget = static_cast<int>(
      std::lround(kInteriorWidth * kInteriorHeight * (kWallFractionMean + kWallFractionStd * rng.normal())));
  std::vector<int> order(rooms.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  shuffle(order, rng);
  for (const int i : order) {
    const Room& room = rooms[static_cast<std::size_t>(i)];
    if (room.v1 - room.v0 + 1 < 2 * kMinRoomDepth + 1) continue;
    const int added = room.u1 - room.u0 + 1 - 3;  // the new wall less an average door
    if (std::abs(canvas.wall_cells() + added - budget) >= std::abs(canvas.wall_cells() - budget)) continue;
    const int v = rng.uniform(room.v0 + kMinRoomDepth, room.v1 - kMinRoomDepth);
    if (!canvas.line_ends_on_walls(along, v, room.u0, room.u1)) continue;
    canvas.draw_wall(along, v, room.u0, room.u1);
    if (!canvas.cut_door(along, v, room.u0, room.u1, rng.uniform(2, 4), rng)) {
      canvas.clear_wall(along, v, room.u0, room.u1);  // a back room without a door would be unreachable
    }
  }
  return canvas.to_map(std::move(name), rng);
}

}  // namespace surveyor::maps::detail
