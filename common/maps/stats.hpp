#pragma once
// The paper's "Datasets characteristics" table for a map set: contour (convex / concave), size in building
// cells and the share of interior walls, as mean (population standard deviation) over the maps.
#include <cstdint>
#include <string>

#include "common/grid/map.hpp"
#include "common/maps/map_set.hpp"

namespace surveyor::maps {

// True when no cell outside the building lies inside (or on) the convex hull of the building cells'
// centres, i.e. the building is a digitally convex shape; a rectangle is, an L is not.
[[nodiscard]] bool outline_convex(const Map& map);

// Obstacle cells inside the building / building cells.
[[nodiscard]] double wall_fraction(const Map& map);

struct MapSetStats {
  std::string kind;
  std::uint64_t seed = 0;
  std::string source;
  int maps = 0;
  int convex = 0;
  int concave = 0;
  double size_mean = 0.0;  // building cells
  double size_std = 0.0;
  double walls_mean = 0.0;  // wall fraction in [0, 1]
  double walls_std = 0.0;
};

[[nodiscard]] MapSetStats compute_stats(const MapSet& set);

// A Markdown table laid out like the paper's; `title` names the set (usually the file).
[[nodiscard]] std::string format_stats_table(const MapSetStats& stats, const std::string& title);

// The same numbers as one JSON object (fractions as fractions, not percent).
[[nodiscard]] std::string format_stats_json(const MapSetStats& stats, const std::string& title);

}  // namespace surveyor::maps
