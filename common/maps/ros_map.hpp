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
#include <optional>
#include <string>
#include <string_view>

#include "common/grid/map.hpp"
#include "common/maps/pgm.hpp"

namespace surveyor::maps {

// Throws std::runtime_error naming the YAML or image file and the missing or bad field.
[[nodiscard]] Map read_ros_map(const std::filesystem::path& yaml_path);

// The checked fields of a map_server YAML file (what read_ros_map uses; `origin` is checked, not kept).
struct RosMapYaml {
  std::string image;                // image file name, relative to the YAML file's folder
  double resolution = 0.05;         // metres per cell, > 0
  int negate = 0;                   // 0 or 1
  double occupied_thresh = 0.65;    // p > occupied_thresh is a wall
  double free_thresh = 0.196;       // p < free_thresh is free; 0 <= free_thresh < occupied_thresh <= 1
  std::optional<Cell> start;        // surveyor_start, when present
  std::optional<std::string> name;  // surveyor_name, when present
};

// The in-memory halves of read_ros_map, for callers (and fuzzers) that hold the bytes: parse the YAML text,
// then threshold its image. Both throw std::runtime_error naming `source`.
[[nodiscard]] RosMapYaml parse_ros_map_yaml(std::string_view text, const std::string& source);
[[nodiscard]] Map ros_map_from_image(const RosMapYaml& yaml, const GrayImage& image, std::string name,
                                     const std::string& source);

// Writes `yaml_path` and the image beside it as <yaml stem>.pgm.
void write_ros_map(const Map& map, const std::filesystem::path& yaml_path, double resolution = 0.05);

}  // namespace surveyor::maps
