#pragma once
// ROS map_server maps: a YAML file (image, resolution, origin, negate, occupied_thresh, free_thresh,
// mode) next to a PGM image. Image row 0 is map row 0 (the top); x is the image column.
//
// Export writes free 254, building wall 0 and outside-the-building 205 (ROS "unknown"), trinary mode, plus
// two keys ROS ignores: `surveyor_start: [x, y]` (cells) and `surveyor_name`.
// Import thresholds the ROS way (occupancy p = (255 - v) / 255, or v / 255 with negate: p > occupied_thresh
// is a wall, p < free_thresh free, otherwise unknown = outside the building), then normalises the building
// with building_from_occupancy. The start is `surveyor_start` when present.
#include <filesystem>

#include "common/grid/map.hpp"

namespace surveyor::maps {

// Throws std::runtime_error naming the YAML or image file and the missing or bad field.
[[nodiscard]] Map read_ros_map(const std::filesystem::path& yaml_path);

// Writes `yaml_path` and the image beside it as <yaml stem>.pgm.
void write_ros_map(const Map& map, const std::filesystem::path& yaml_path, double resolution = 0.05);

}  // namespace surveyor::maps
