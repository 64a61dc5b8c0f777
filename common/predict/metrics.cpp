#include "common/predict/metrics.hpp"

#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/models/map_predictor.hpp"

namespace surveyor::predict {
namespace {

double ratio(std::int64_t a, std::int64_t b) { return b == 0 ? 0.0 : static_cast<double>(a) / static_cast<double>(b); }

double f1(double precision, double recall) {
  return precision + recall > 0.0 ? 2.0 * precision * recall / (precision + recall) : 0.0;
}

ClassScores class_scores(const Confusion& c, std::size_t k) {
  const std::int64_t hit = c[k][k];
  const std::int64_t decided_k = c[0][k] + c[1][k];
  const std::int64_t truth_k = c[k][0] + c[k][1] + c[k][2];
  ClassScores s;
  s.precision = ratio(hit, decided_k);
  s.recall = ratio(hit, truth_k);
  s.f1 = f1(s.precision, s.recall);
  s.recall_decided = ratio(hit, c[k][0] + c[k][1]);
  s.f1_decided = f1(s.precision, s.recall_decided);
  return s;
}

std::size_t decided_class(std::uint8_t code) {
  switch (code) {
    case models::kCellFree:
    case models::kCellAgent: return 0;
    case models::kCellObstacle: return 1;
    case models::kCellUnknown: return 2;
    default: throw std::invalid_argument(fmt::format("PredictionCounts::add: cell code {}", code));
  }
}

}  // namespace

Scores score(const Confusion& c) {
  Scores s;
  s.free = class_scores(c, 0);
  s.obstacle = class_scores(c, 1);
  for (const auto& row : c)
    for (std::int64_t v : row) s.cells += v;
  const std::int64_t undecided = c[0][2] + c[1][2];
  s.decided = ratio(s.cells - undecided, s.cells);
  s.accuracy = ratio(c[0][0] + c[1][1], s.cells - undecided);
  return s;
}

nlohmann::json to_json(const Scores& s) {
  auto cls = [](const ClassScores& c) {
    return nlohmann::json{{"precision", c.precision},
                          {"recall", c.recall},
                          {"f1", c.f1},
                          {"recall_decided", c.recall_decided},
                          {"f1_decided", c.f1_decided}};
  };
  return {{"free", cls(s.free)},  {"obstacle", cls(s.obstacle)},
          {"min_f1", s.min_f1()}, {"min_f1_decided", s.min_f1_decided()},
          {"decided", s.decided}, {"accuracy", s.accuracy},
          {"cells", s.cells}};
}

void PredictionCounts::add(const Map& truth, std::span<const std::uint8_t> observed,
                           std::span<const std::uint8_t> map) {
  const auto n = static_cast<std::size_t>(truth.cell_count());
  if (observed.size() != n || map.size() != n) {
    throw std::invalid_argument(
        fmt::format("PredictionCounts::add: map {} has {} cells, observation {}, synthesised map {}", truth.name, n,
                    observed.size(), map.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (truth.building[i] == 0) continue;
    const std::size_t t = truth.obstacle[i] != 0 ? 1 : 0;
    const std::size_t d = decided_class(map[i]);
    ++synthesized[t][d];
    ++building_cells;
    if (observed[i] == models::kCellUnknown) {
      ++unobserved[t][d];
    } else {
      ++observed_cells;
    }
  }
  ++maps;
}

PredictionCounts& PredictionCounts::operator+=(const PredictionCounts& o) {
  for (std::size_t t = 0; t < 2; ++t) {
    for (std::size_t d = 0; d < 3; ++d) {
      synthesized[t][d] += o.synthesized[t][d];
      unobserved[t][d] += o.unobserved[t][d];
    }
  }
  building_cells += o.building_cells;
  observed_cells += o.observed_cells;
  maps += o.maps;
  return *this;
}

}  // namespace surveyor::predict
