// Fuzz target: a ROS map_server map (common/maps/ros_map.hpp, common/maps/pgm.hpp). The input is the YAML
// text, a NUL byte, then the PGM image; each half is parsed on its own, then the two together.
#include <algorithm>
#include <optional>
#include <stdexcept>

#include "common/maps/pgm.hpp"
#include "common/maps/ros_map.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surveyor;
  const std::span<const std::uint8_t> input(data, size);
  const auto nul = std::find(input.begin(), input.end(), std::uint8_t{0});
  const std::string_view yaml_text = fuzz::as_text(input.first(static_cast<std::size_t>(nul - input.begin())));
  const std::string_view pgm_bytes =
      nul == input.end() ? std::string_view()
                         : fuzz::as_text(input.subspan(static_cast<std::size_t>(nul - input.begin()) + 1));

  std::optional<maps::GrayImage> image;
  try {
    image = maps::parse_pgm(pgm_bytes, "fuzz.pgm");
    if (image->width < 1 || image->height < 1 || image->width > kMaxMapSide || image->height > kMaxMapSide ||
        image->pixels.size() != static_cast<std::size_t>(image->width) * static_cast<std::size_t>(image->height)) {
      fuzz::fuzz_fail("parse_pgm accepted an image whose size does not match its pixels");
    }
  } catch (const std::runtime_error& e) {
    fuzz::expect_names_source(e, "fuzz.pgm");
  }
  std::optional<maps::RosMapYaml> yaml;
  try {
    yaml = maps::parse_ros_map_yaml(yaml_text, "fuzz.yaml");
  } catch (const std::runtime_error& e) {
    fuzz::expect_names_source(e, "fuzz.yaml");
  }
  if (!image || !yaml) return 0;
  try {
    const Map map = maps::ros_map_from_image(*yaml, *image, "fuzz", "fuzz.yaml");
    validate_map(map, "fuzz.yaml");
    fuzz::note("accepted: ROS map " + std::to_string(map.width) + "x" + std::to_string(map.height));
  } catch (const std::runtime_error& e) {
    fuzz::expect_names_source(e, "fuzz.yaml");
  }
  return 0;
}
