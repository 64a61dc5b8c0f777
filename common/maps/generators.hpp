#pragma once
// The two building generators behind generate_map (internal to common/maps). Each draws one candidate
// building from `rng`; generate_map checks the invariants and redraws from a fresh stream if needed.
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/maps/rng.hpp"

namespace surveyor::maps::detail {

// D1: a 60 x 62 rectangular building (3,720 cells) inside a one-cell outside ring: a straight corridor
// across the building with rooms on both sides, some rooms split front/back, doors 2-4 cells wide.
[[nodiscard]] Map generate_d1(Rng& rng, std::string name);

// D2: a union of axis-aligned rectangles (rectangle, L, T, U, Z, cross, free unions) of lognormal size,
// partitioned into rooms by binary space partitioning, sometimes around a corridor.
[[nodiscard]] Map generate_d2(Rng& rng, std::string name);

// Fisher-Yates with our own Rng, so the order is the same with every standard library.
template <typename T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (int i = static_cast<int>(v.size()) - 1; i > 0; --i) {
    std::swap(v[static_cast<std::size_t>(i)], v[static_cast<std::size_t>(rng.uniform(0, i))]);
  }
}

}  // namespace surveyor::maps::detail
