#include "common/planning/episode.hpp"

#include <chrono>

namespace surveyor::planning {

EpisodeRecord run_episode(Planner& planner, const Map& map, const sim::EnvConfig& config) {
  sim::MappingEnv env(config);
  sim::StepResult r = env.reset(map);
  planner.reset();
  const std::int64_t fallback_before = planner.fallback_moves();
  EpisodeRecord rec;
  rec.map_id = map.name;
  rec.exposure_curve.push_back(static_cast<float>(env.exposure()));
  rec.path.push_back(env.agent());
  std::chrono::steady_clock::duration thinking{};
  while (!r.done) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto action = planner.act(PlannerInput{env.knowledge(), env.agent(), env.rays()});
    thinking += std::chrono::steady_clock::now() - t0;
    if (!action) {
      rec.gave_up = true;
      break;
    }
    r = env.step(*action);
    rec.collisions += r.collided ? 1 : 0;
    rec.exposure_curve.push_back(static_cast<float>(env.exposure()));
    rec.path.push_back(env.agent());
  }
  rec.steps = env.steps();
  rec.fallback_moves = static_cast<int>(planner.fallback_moves() - fallback_before);
  rec.success = r.success;
  rec.final_exposure = env.exposure();
  rec.decision_seconds = std::chrono::duration<double>(thinking).count();
  const std::uint8_t* known = env.knowledge().values();
  rec.final_knowledge.assign(known, known + map.cell_count());
  return rec;
}

}  // namespace surveyor::planning
