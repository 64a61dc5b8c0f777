// Fuzz target: HouseExpo JSON import (common/maps/import.hpp) at 0.25 m per cell.
#include <stdexcept>

#include "common/maps/import.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surveyor;
  const std::string source = "fuzz.json";
  try {
    validate_map(maps::parse_houseexpo(fuzz::as_text(std::span(data, size)), 0.25, "fuzz", source), source);
    fuzz::note("accepted: HouseExpo map");
  } catch (const std::runtime_error& e) {
    fuzz::expect_names_source(e, source);
  }
  return 0;
}
