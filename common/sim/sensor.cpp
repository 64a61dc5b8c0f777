#include "common/sim/sensor.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::sim {
namespace {

// Exact grid traversal (Amanatides & Woo) of the segment from (0.5, 0.5) in direction (cx, cy) for
// length `range`, starting in cell (0, 0). Coordinates: x right, y down (rows).
void trace(double cx, double cy, double range, std::vector<CellOffset>& out) {
  // Snap directions that are axis-aligned up to rounding (cos(90 deg) is 6e-17, not 0).
  constexpr double kSnap = 1e-12;
  if (std::abs(cx) < kSnap) cx = 0.0;
  if (std::abs(cy) < kSnap) cy = 0.0;
  const int step_x = cx > 0 ? 1 : (cx < 0 ? -1 : 0);
  const int step_y = cy > 0 ? 1 : (cy < 0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Distance along the ray to the first vertical / horizontal cell boundary, and between boundaries.
  const double delta_x = step_x != 0 ? 1.0 / std::abs(cx) : kInf;
  const double delta_y = step_y != 0 ? 1.0 / std::abs(cy) : kInf;
  double t_x = step_x != 0 ? 0.5 * delta_x : kInf;
  double t_y = step_y != 0 ? 0.5 * delta_y : kInf;
  int x = 0;
  int y = 0;
  // Relative tolerance for "the ray crosses a corner": both boundaries at the same distance.
  constexpr double kTie = 1e-9;
  while (true) {
    const double t = std::min(t_x, t_y);
    if (t >= range) break;
    if (std::abs(t_x - t_y) <= kTie * t) {  // through a corner: straight into the diagonal cell
      x += step_x;
      y += step_y;
      t_x += delta_x;
      t_y += delta_y;
    } else if (t_x < t_y) {
      x += step_x;
      t_x += delta_x;
    } else {
      y += step_y;
      t_y += delta_y;
    }
    out.push_back(CellOffset{static_cast<std::int16_t>(x), static_cast<std::int16_t>(y)});
  }
}

}  // namespace

RayTable::RayTable(const SensorConfig& config) : config_(config) {
  if (config.num_rays < 1 || config.num_rays > 360) {
    throw std::invalid_argument(fmt::format("RayTable: num_rays {} is outside 1..360", config.num_rays));
  }
  if (config.range < 1 || config.range > 500) {
    throw std::invalid_argument(fmt::format("RayTable: range {} is outside 1..500", config.range));
  }
  ray_begin_.push_back(0);
  for (int r = 0; r < config.num_rays; ++r) {
    const double angle = 2.0 * std::numbers::pi * r / config.num_rays;
    // Counter-clockwise on screen: y grows downwards, so "up" is -y.
    trace(std::cos(angle), -std::sin(angle), static_cast<double>(config.range), offsets_);
    ray_begin_.push_back(static_cast<std::uint32_t>(offsets_.size()));
  }
}

}  // namespace surveyor::sim
