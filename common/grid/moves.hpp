#pragma once
// The 8 actions of the paper, in its order: up, up-right, right, down-right, down, down-left, left, up-left.
// "Up" is towards row 0 (decreasing y).
//
// Move rule (also used by every planner's path search, so a planned path is always executable):
//  - the target cell must be inside the grid and free;
//  - a diagonal move additionally needs both orthogonal cells it passes between to be free: the agent
//    cannot cut a wall corner nor squeeze between two diagonally touching obstacles.
// A move that breaks the rule is not executed and counts as a collision.
#include <array>
#include <cstdint>

#include "common/grid/map.hpp"

namespace surveyor {

inline constexpr int kNumMoves = 8;
inline constexpr std::array<int, kNumMoves> kMoveDx{0, 1, 1, 1, 0, -1, -1, -1};
inline constexpr std::array<int, kNumMoves> kMoveDy{-1, -1, 0, 1, 1, 1, 0, -1};

[[nodiscard]] inline Cell move_target(Cell from, int action) {
  return Cell{from.x + kMoveDx[static_cast<std::size_t>(action)], from.y + kMoveDy[static_cast<std::size_t>(action)]};
}

// `obstacle` is a row-major [height * width] grid where non-zero is an obstacle.
[[nodiscard]] inline bool move_allowed(const std::uint8_t* obstacle, int width, int height, Cell from, int action) {
  const int dx = kMoveDx[static_cast<std::size_t>(action)];
  const int dy = kMoveDy[static_cast<std::size_t>(action)];
  const int tx = from.x + dx;
  const int ty = from.y + dy;
  if (tx < 0 || ty < 0 || tx >= width || ty >= height) return false;
  if (obstacle[ty * width + tx] != 0) return false;
  if (dx != 0 && dy != 0) {
    if (obstacle[from.y * width + tx] != 0 || obstacle[ty * width + from.x] != 0) return false;
  }
  return true;
}

}  // namespace surveyor
