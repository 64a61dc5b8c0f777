#pragma once
// Strict reader and writer for 8-bit PGM images (P5 binary and P2 ASCII, maxval 255), the image format of
// ROS map_server maps. Every header field and the pixel data length are checked.
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace surveyor::maps {

struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // [height * width], row-major, row 0 at the top
};

// Parses `data` read from `source`; throws std::runtime_error naming `source` and the bad field.
[[nodiscard]] GrayImage parse_pgm(std::string_view data, std::string_view source);
[[nodiscard]] GrayImage read_pgm(const std::filesystem::path& path);

// Writes binary P5 with write_file_atomically.
void write_pgm(const GrayImage& image, const std::filesystem::path& path);

}  // namespace surveyor::maps
