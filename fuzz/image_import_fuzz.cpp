// Fuzz target: PNG and DungeonMaps import (common/maps/import.hpp) from encoded image bytes, decoded with
// OpenCV as import_png / import_dungeon do. Good input must give a map that passes validate_map.
#include <optional>
#include <stdexcept>

#include "common/maps/import.hpp"
#include "common/maps/render.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surveyor;
  const std::string source = "fuzz.png";
  std::optional<maps::RgbImage> image;
  try {
    image = maps::decode_rgb_image(std::span(data, size), source);
  } catch (const std::runtime_error& e) {
    fuzz::expect_names_source(e, source);
    return 0;
  }
  if (image->rgb.size() != static_cast<std::size_t>(image->width) * static_cast<std::size_t>(image->height) * 3) {
    fuzz::fuzz_fail("decode_rgb_image returned a buffer that does not match its size");
  }
  for (const int downscale : {1, 8}) {
    try {
      validate_map(maps::import_png_image(*image, downscale, "fuzz", source), source);
      fuzz::note("accepted: png import");
    } catch (const std::runtime_error& e) {
      fuzz::expect_names_source(e, source);
    }
    try {
      validate_map(maps::import_dungeon_image(*image, downscale, "fuzz", source), source);
      fuzz::note("accepted: dungeon import");
    } catch (const std::runtime_error& e) {
      fuzz::expect_names_source(e, source);
    }
  }
  return 0;
}
