#pragma once
// Properties every generated map has (and imported maps are normalised to), beyond validate_map:
//  - every free building cell is reachable from the start under the move rule (all_free_cells_reachable);
//  - every wall cell inside the building is 4-adjacent to a free cell. A wall buried among other walls can
//    never be hit by a range sensor ray, so a map with one could never reach 100% exposure.
#include <string>

#include "common/grid/map.hpp"

namespace surveyor::maps {

[[nodiscard]] bool every_wall_seeable(const Map& map);

// Empty when `map` passes validate_map and both properties above; otherwise the first problem, in words.
[[nodiscard]] std::string invariant_violation(const Map& map);

}  // namespace surveyor::maps
