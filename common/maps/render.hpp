#pragma once
// Pictures of maps: free white, building walls black, outside the building mid-gray, the start blue.
// Evaluation draws paths on top with fill_cell. OpenCV stays inside render.cpp.
#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "common/grid/map.hpp"

namespace surveyor::maps {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // [height * width * 3], row-major, R G B
};

inline constexpr std::array<std::uint8_t, 3> kFreeColour{255, 255, 255};
inline constexpr std::array<std::uint8_t, 3> kWallColour{0, 0, 0};
inline constexpr std::array<std::uint8_t, 3> kOutsideColour{128, 128, 128};
inline constexpr std::array<std::uint8_t, 3> kStartColour{0, 0, 255};

// Each cell becomes a `scale` x `scale` block; throws std::invalid_argument unless 1 <= scale <= 64.
[[nodiscard]] RgbImage render_map(const Map& map, int scale);

// Paints cell `cell` of an image rendered at `scale`; cells outside the image are ignored.
void fill_cell(RgbImage& image, Cell cell, int scale, std::array<std::uint8_t, 3> colour);

// Writes a PNG; throws std::runtime_error naming `path` if encoding or writing fails.
void write_png(const RgbImage& image, const std::filesystem::path& path);

// Reads a PNG, JPEG, BMP or PNM image as 8-bit RGB (other formats are refused before OpenCV sees them);
// throws std::runtime_error naming `path`.
[[nodiscard]] RgbImage read_rgb_image(const std::filesystem::path& path);
// Decodes an encoded PNG, JPEG, BMP or PNM image already in memory; errors name `source`.
[[nodiscard]] RgbImage decode_rgb_image(std::span<const std::uint8_t> encoded, const std::string& source);

}  // namespace surveyor::maps
