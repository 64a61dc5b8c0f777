#pragma once
// Small hand-drawn maps for tests. Each row is a string: '#' obstacle inside the building, '.' free,
// 'S' the start (free), ' ' outside the building (stored as an obstacle with building = 0).
#include <string>
#include <vector>

#include "common/grid/map.hpp"

namespace surveyor::testing {

[[nodiscard]] Map map_from_ascii(const std::vector<std::string>& rows, std::string name = "ascii");

// A rectangular room of `w` x `h` free cells inside a one-cell ring of outer wall (not part of the
// building), start at the room's top-left free cell unless given.
[[nodiscard]] Map empty_room(int w, int h);

}  // namespace surveyor::testing
