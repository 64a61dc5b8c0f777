#pragma once
// How good a synthesised map is, against the true building. Only building cells count (the outside is
// known a priori). Each cell has a true class (free / obstacle) and a decided one (free / obstacle /
// unknown); counts are kept twice: over every building cell of the synthesised map (observed cells
// overlaid, as the planners and the paper's F1 see it) and over the cells the observation left unknown
// (what the network alone contributed).
//
//   precision_c = cells decided c that are c / cells decided c
//   recall_c    = cells decided c that are c / cells that are c      (an undecided cell is a miss)
//   F1_c        = 2 P R / (P + R)                                    (0 when P + R = 0)
// and over the decided cells only (the thresholded prediction scored on the cells it commits to; an
// undecided cell is neither right nor wrong, it costs exposure instead; docs/PREDICTOR.md, "Scores"):
//   recall_decided_c = cells decided c that are c / cells that are c and decided (either class)
//   f1_decided_c     = 2 P recall_decided / (P + recall_decided)
//   decided     = decided cells / cells  (over the building: the paper's "exposure with prediction")
//   accuracy    = correct decided cells / decided cells
#include <array>
#include <cstdint>
#include <span>

#include <nlohmann/json_fwd.hpp>

#include "common/grid/map.hpp"

namespace surveyor::predict {

// [truth: 0 free, 1 obstacle][decided: 0 free, 1 obstacle, 2 unknown]
using Confusion = std::array<std::array<std::int64_t, 3>, 2>;

struct ClassScores {
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  double recall_decided = 0.0;
  double f1_decided = 0.0;
};

struct Scores {
  ClassScores free;
  ClassScores obstacle;
  double decided = 0.0;
  double accuracy = 0.0;
  std::int64_t cells = 0;
  [[nodiscard]] double min_f1() const { return free.f1 < obstacle.f1 ? free.f1 : obstacle.f1; }
  [[nodiscard]] double min_f1_decided() const {
    return free.f1_decided < obstacle.f1_decided ? free.f1_decided : obstacle.f1_decided;
  }
};

[[nodiscard]] Scores score(const Confusion& confusion);
[[nodiscard]] nlohmann::json to_json(const Scores& scores);

struct PredictionCounts {
  Confusion synthesized{};  // every building cell of the synthesised map
  Confusion unobserved{};   // building cells the observation left unknown
  std::int64_t building_cells = 0;
  std::int64_t observed_cells = 0;  // building cells the observation knew
  std::int64_t maps = 0;

  // Adds one map: `observed` and the synthesised `map` are [height * width] cell codes over `truth`'s grid.
  // Throws std::invalid_argument on a size mismatch or an unknown code.
  void add(const Map& truth, std::span<const std::uint8_t> observed, std::span<const std::uint8_t> map);
  PredictionCounts& operator+=(const PredictionCounts& other);
  [[nodiscard]] double observed_fraction() const {
    return building_cells == 0 ? 0.0 : static_cast<double>(observed_cells) / static_cast<double>(building_cells);
  }
};

}  // namespace surveyor::predict
