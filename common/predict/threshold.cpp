#include "common/predict/threshold.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "common/models/map_predictor.hpp"

namespace surveyor::predict {
namespace {

constexpr const char* kDeltaFreeKey = "predictor.delta_free";
constexpr const char* kDeltaObstacleKey = "predictor.delta_obstacle";

void check_delta(double value, std::string_view field, std::string_view source) {
  if (!std::isfinite(value) || value < 0.0 || value > 1.0) {
    throw std::invalid_argument(fmt::format("{}: {} = {} is not in [0, 1]", source, field, value));
  }
}

}  // namespace

void validate(const Thresholds& t, std::string_view source) {
  check_delta(t.delta_free, "delta_free", source);
  check_delta(t.delta_obstacle, "delta_obstacle", source);
}

std::uint8_t threshold_cell(float p, const Thresholds& t) {
  const double q = static_cast<double>(p);
  if (q <= t.free_at_most()) return models::kCellFree;
  if (q >= t.obstacle_at_least()) return models::kCellObstacle;
  return models::kCellUnknown;
}

void threshold(std::span<const float> probabilities, const Thresholds& t, std::span<std::uint8_t> out) {
  if (out.size() != probabilities.size()) {
    throw std::invalid_argument(
        fmt::format("threshold: {} probabilities, {} output cells", probabilities.size(), out.size()));
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = threshold_cell(probabilities[i], t);
}

void overlay(std::span<const std::uint8_t> observed, std::span<std::uint8_t> map) {
  if (observed.size() != map.size()) {
    throw std::invalid_argument(fmt::format("overlay: {} observed cells, {} map cells", observed.size(), map.size()));
  }
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (observed[i] != models::kCellUnknown) map[i] = observed[i];
  }
}

std::vector<std::uint8_t> synthesize(std::span<const std::uint8_t> observed, std::span<const float> probabilities,
                                     const Thresholds& t) {
  std::vector<std::uint8_t> map(probabilities.size());
  threshold(probabilities, t, map);
  overlay(observed, map);
  return map;
}

void write_thresholds(const Thresholds& t, nn::Metadata& metadata) {
  metadata[kDeltaFreeKey] = fmt::format("{}", t.delta_free);
  metadata[kDeltaObstacleKey] = fmt::format("{}", t.delta_obstacle);
}

bool has_thresholds(const nn::Metadata& metadata) {
  return metadata.contains(kDeltaFreeKey) && metadata.contains(kDeltaObstacleKey);
}

Thresholds read_thresholds(const nn::Metadata& metadata, std::string_view source) {
  auto read = [&](const char* key) {
    const auto it = metadata.find(key);
    if (it == metadata.end()) throw std::runtime_error(fmt::format("{}: no '{}' in the metadata", source, key));
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(it->second, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != it->second.size()) {
      throw std::runtime_error(fmt::format("{}: '{}' = '{}' is not a number", source, key, it->second));
    }
    return value;
  };
  Thresholds t{.delta_free = read(kDeltaFreeKey), .delta_obstacle = read(kDeltaObstacleKey)};
  try {
    validate(t, source);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(e.what());
  }
  return t;
}

}  // namespace surveyor::predict
