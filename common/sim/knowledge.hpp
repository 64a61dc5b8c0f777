#pragma once
// What the agent knows of the building: the accumulated observation map of the paper, one value per cell,
// and how much of the building it has exposed so far.
#include <cstdint>
#include <vector>

#include "common/grid/map.hpp"

namespace surveyor::sim {

// The paper's state values (section "State and memory"): free < unknown < obstacle << agent.
inline constexpr std::uint8_t kFreeValue = 0;
inline constexpr std::uint8_t kUnknownValue = 15;
inline constexpr std::uint8_t kObstacleValue = 30;
inline constexpr std::uint8_t kAgentValue = 255;

class KnowledgeMap {
 public:
  KnowledgeMap() = default;
  // Everything unknown except the cells outside the building, which are known obstacles from the start:
  // the building's outer boundary is given a priori.
  explicit KnowledgeMap(const Map& truth);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  // [height * width] row-major cell values (kFreeValue / kUnknownValue / kObstacleValue).
  [[nodiscard]] const std::uint8_t* values() const { return values_.data(); }
  [[nodiscard]] std::uint8_t at(int x, int y) const { return values_[static_cast<std::size_t>(y * width_ + x)]; }
  [[nodiscard]] bool is_unknown(int i) const { return values_[static_cast<std::size_t>(i)] == kUnknownValue; }

  // Marks cell i with its true value; returns true when a building cell went from unknown to known.
  bool reveal(int i, bool obstacle) {
    auto& v = values_[static_cast<std::size_t>(i)];
    if (v != kUnknownValue) return false;
    v = obstacle ? kObstacleValue : kFreeValue;
    ++exposed_;
    return true;
  }

  [[nodiscard]] int exposed_cells() const { return exposed_; }
  [[nodiscard]] int building_cells() const { return building_cells_; }
  // E of the paper: exposed building cells / building cells, in [0, 1].
  [[nodiscard]] double exposure() const { return static_cast<double>(exposed_) / building_cells_; }

 private:
  int width_ = 0;
  int height_ = 0;
  int building_cells_ = 1;
  int exposed_ = 0;
  std::vector<std::uint8_t> values_;
};

}  // namespace surveyor::sim
