#include "common/planning/episode.hpp"

#include <chrono>
#include <stdexcept>

namespace surveyor::planning {

MapScore score_map(const Map& truth, std::span<const std::uint8_t> cells) {
  if (cells.size() != static_cast<std::size_t>(truth.cell_count()))
    throw std::invalid_argument("score_map: the map does not have the truth's size");
  MapScore s;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (truth.building[i] == 0) continue;
    ++s.building_cells;
    const bool wall = truth.obstacle[i] != 0;
    if (cells[i] == sim::kFreeValue) {
      ++s.decided;
      ++s.free_decided;
      s.free_correct += wall ? 0 : 1;
      s.correct += wall ? 0 : 1;
    } else if (cells[i] == sim::kObstacleValue) {
      ++s.decided;
      ++s.obstacle_decided;
      s.obstacle_correct += wall ? 1 : 0;
      s.correct += wall ? 1 : 0;
    }
  }
  return s;
}

double decided_fraction(const Map& truth, std::span<const std::uint8_t> cells) {
  const MapScore s = score_map(truth, cells);
  return s.building_cells > 0 ? static_cast<double>(s.decided) / s.building_cells : 0.0;
}

EpisodeRecord run_episode(Planner& planner, const Map& map, const sim::EnvConfig& config) {
  sim::MappingEnv env(config);
  sim::StepResult r = env.reset(map);
  planner.reset();
  auto* synthesis = dynamic_cast<MapSynthesis*>(&planner);
  const auto* cost = dynamic_cast<const PredictionCost*>(&planner);
  const std::int64_t fallback_before = planner.fallback_moves();
  const std::vector<std::int64_t> decisions_before = planner.decisions();
  const std::int64_t predictions_before = cost != nullptr ? cost->predictions() : 0;
  const double prediction_seconds_before = cost != nullptr ? cost->prediction_seconds() : 0.0;
  EpisodeRecord rec;
  rec.map_id = map.name;
  rec.prediction = synthesis != nullptr;
  std::chrono::steady_clock::duration thinking{};
  // The episode's exposure: observed, or with prediction (the synthesised map of the current knowledge;
  // the planner's next act() reuses the same synthesis, so the predictor runs once per knowledge state).
  auto exposure = [&] {
    if (synthesis == nullptr) return env.exposure();
    const auto t0 = std::chrono::steady_clock::now();
    const auto cells = synthesis->synthesized(env.knowledge());
    thinking += std::chrono::steady_clock::now() - t0;
    return decided_fraction(map, cells);
  };
  double e = exposure();
  bool success = r.success || e >= config.target_exposure;
  rec.exposure_curve.push_back(static_cast<float>(e));
  rec.path.push_back(env.agent());
  while (!r.done && !success) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto action = planner.act(PlannerInput{env.knowledge(), env.agent(), env.rays()});
    thinking += std::chrono::steady_clock::now() - t0;
    if (!action) {
      rec.gave_up = true;
      break;
    }
    r = env.step(*action);
    rec.collisions += r.collided ? 1 : 0;
    e = exposure();
    success = r.success || e >= config.target_exposure;
    rec.exposure_curve.push_back(static_cast<float>(e));
    rec.path.push_back(env.agent());
  }
  rec.steps = env.steps();
  rec.fallback_moves = static_cast<int>(planner.fallback_moves() - fallback_before);
  const std::vector<std::int64_t> decisions_after = planner.decisions();
  for (std::size_t a = 0; a < decisions_after.size(); ++a)
    rec.decisions.push_back(static_cast<int>(decisions_after[a] - decisions_before[a]));
  rec.success = success;
  rec.final_exposure = e;
  rec.final_observed_exposure = env.exposure();
  rec.decision_seconds = std::chrono::duration<double>(thinking).count();
  const std::uint8_t* known = env.knowledge().values();
  rec.final_knowledge.assign(known, known + map.cell_count());
  if (cost != nullptr) {
    rec.predictions = cost->predictions() - predictions_before;
    rec.prediction_seconds = cost->prediction_seconds() - prediction_seconds_before;
  }
  if (synthesis != nullptr) {
    rec.map_score = score_map(map, synthesis->synthesized(env.knowledge()));
  } else {
    rec.map_score = score_map(map, rec.final_knowledge);
  }
  return rec;
}

}  // namespace surveyor::planning
