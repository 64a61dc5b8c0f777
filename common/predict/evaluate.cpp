#include "common/predict/evaluate.hpp"

#include <algorithm>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

namespace surveyor::predict {

std::vector<LevelSamples> level_samples(const std::vector<Map>& maps, std::span<const double> levels,
                                        const sim::EnvConfig& config, int threads) {
  if (!std::is_sorted(levels.begin(), levels.end())) throw std::invalid_argument("level_samples: levels must ascend");
  if (threads < 1) throw std::invalid_argument(fmt::format("level_samples: threads = {}", threads));
  std::vector<std::vector<Sample>> per_map(maps.size());
  auto work = [&](std::size_t first) {
    for (std::size_t m = first; m < maps.size(); m += static_cast<std::size_t>(threads)) {
      per_map[m] = frontier_snapshots(maps[m], static_cast<int>(m), levels, config);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, static_cast<std::size_t>(t));
  work(0);
  for (auto& t : pool) t.join();
  std::vector<LevelSamples> out(levels.size());
  for (std::size_t l = 0; l < levels.size(); ++l) out[l].level = levels[l];
  for (auto& samples : per_map) {
    for (std::size_t l = 0; l < samples.size(); ++l) out[l].samples.push_back(std::move(samples[l]));
  }
  return out;
}

std::vector<std::vector<float>> predict_samples(models::MapPredictor& model, const std::vector<Map>& maps,
                                                const std::vector<Sample>& samples, int batch) {
  std::vector<std::vector<float>> out(samples.size());
  std::vector<std::uint8_t> cells;
  std::vector<float> p;
  std::size_t i = 0;
  while (i < samples.size()) {
    const Map& first = maps[static_cast<std::size_t>(samples[i].map)];
    std::size_t j = i;
    cells.clear();
    while (j < samples.size() && j - i < static_cast<std::size_t>(batch)) {
      const Map& m = maps[static_cast<std::size_t>(samples[j].map)];
      if (m.width != first.width || m.height != first.height) break;
      cells.insert(cells.end(), samples[j].observed.begin(), samples[j].observed.end());
      ++j;
    }
    model.predict(cells, static_cast<int>(j - i), first.height, first.width, p);
    const auto n = static_cast<std::size_t>(first.cell_count());
    for (std::size_t k = i; k < j; ++k) {
      out[k].assign(p.begin() + static_cast<std::ptrdiff_t>((k - i) * n),
                    p.begin() + static_cast<std::ptrdiff_t>((k - i + 1) * n));
    }
    i = j;
  }
  return out;
}

PredictionCounts count_predictions(const std::vector<Map>& maps, const std::vector<Sample>& samples,
                                   const std::vector<std::vector<float>>& probabilities, const Thresholds& t) {
  PredictionCounts counts;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Map& truth = maps[static_cast<std::size_t>(samples[i].map)];
    counts.add(truth, samples[i].observed, synthesize(samples[i].observed, probabilities[i], t));
  }
  return counts;
}

TuneResult tune_thresholds(const std::vector<Map>& maps, const std::vector<Sample>& samples,
                           const std::vector<std::vector<float>>& probabilities, const TuneConfig& config) {
  if (config.grid.empty()) throw std::invalid_argument("tune_thresholds: empty δ grid");
  for (double d : config.grid) validate(Thresholds{d, d}, "tune_thresholds grid");
  if (!(config.target_precision > 0.0 && config.target_precision <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("tune_thresholds: target_precision = {} is not in (0, 1]", config.target_precision));
  }
  // For every δ and class: decided unobserved building cells, and how many of them are right.
  const std::size_t g = config.grid.size();
  std::vector<std::int64_t> decided[2] = {std::vector<std::int64_t>(g), std::vector<std::int64_t>(g)};
  std::vector<std::int64_t> right[2] = {std::vector<std::int64_t>(g), std::vector<std::int64_t>(g)};
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Map& truth = maps[static_cast<std::size_t>(samples[s].map)];
    const auto& p = probabilities[s];
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (truth.building[i] == 0 || samples[s].observed[i] != models::kCellUnknown) continue;
      const bool wall = truth.obstacle[i] != 0;
      const double q = static_cast<double>(p[i]);
      for (std::size_t k = 0; k < g; ++k) {
        const Thresholds t{config.grid[k], config.grid[k]};
        if (q <= t.free_at_most()) {
          ++decided[0][k];
          right[0][k] += wall ? 0 : 1;
        } else if (q >= t.obstacle_at_least()) {
          ++decided[1][k];
          right[1][k] += wall ? 1 : 0;
        }
      }
    }
  }
  TuneResult result;
  result.met = true;
  const char* names[2] = {"free", "obstacle"};
  double chosen[2] = {0.0, 0.0};
  for (int c = 0; c < 2; ++c) {
    const auto u = static_cast<std::size_t>(c);
    nlohmann::json rows = nlohmann::json::array();
    int pick = -1;
    int best = -1;
    double best_precision = -1.0;
    for (std::size_t k = 0; k < g; ++k) {
      const double precision =
          decided[u][k] == 0 ? 0.0 : static_cast<double>(right[u][k]) / static_cast<double>(decided[u][k]);
      rows.push_back({{"delta", config.grid[k]}, {"decided_unobserved", decided[u][k]}, {"precision", precision}});
      if (decided[u][k] > 0 && precision >= config.target_precision && pick < 0) pick = static_cast<int>(k);
      if (decided[u][k] > 0 && precision > best_precision) {
        best_precision = precision;
        best = static_cast<int>(k);
      }
    }
    if (pick < 0) {
      result.met = false;
      pick = best < 0 ? static_cast<int>(g) - 1 : best;
    }
    chosen[c] = config.grid[static_cast<std::size_t>(pick)];
    result.table[names[c]] = rows;
  }
  result.thresholds = Thresholds{.delta_free = chosen[0], .delta_obstacle = chosen[1]};
  return result;
}

}  // namespace surveyor::predict
