#include "common/rl/goal_headroom.hpp"

#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "common/planning/frontier_planner.hpp"

namespace surveyor::rl {
namespace {

// An episode's outcome, ordered so that a success beats any failure and fewer steps beat more.
struct Outcome {
  int steps = 0;
  bool success = false;
  [[nodiscard]] bool better_than(const Outcome& o) const {
    return success != o.success ? success : (success && steps < o.steps);
  }
};

// Drives `env` with a fresh default frontier planner until the episode ends (or nothing is reachable).
Outcome finish_with_planner(sim::MappingEnv& env, std::vector<int>* moves = nullptr) {
  planning::FrontierPlanner planner(planning::FrontierConfig{});
  while (!env.done()) {
    const std::optional<int> a = planner.act({env.knowledge(), env.agent(), env.rays()});
    if (!a) break;
    if (moves != nullptr) moves->push_back(*a);
    (void)env.step(*a);
  }
  return Outcome{env.steps(), env.exposure() >= env.config().target_exposure};
}

}  // namespace

void validate_headroom_config(const HeadroomConfig& config) {
  if (config.stride < 1)
    throw std::invalid_argument(fmt::format("goal headroom: stride {} must be >= 1", config.stride));
  if (config.goals.max_moves < 1)
    throw std::invalid_argument(fmt::format("goal headroom: goal max_moves {} must be >= 1", config.goals.max_moves));
  sim::validate_env_config(config.env);
}

HeadroomRecord goal_headroom(const Map& map, const HeadroomConfig& config) {
  validate_headroom_config(config);
  HeadroomRecord r;
  r.map_id = map.name;
  sim::MappingEnv env(config.env);
  env.reset(map);
  std::vector<int> moves;
  const Outcome planner = finish_with_planner(env, &moves);
  r.planner_steps = planner.steps;
  r.planner_success = planner.success;
  Outcome best = planner;
  auto replay_to = [&](sim::MappingEnv& e, std::size_t t) {
    e.reset(map);
    for (std::size_t j = 0; j < t; ++j) (void)e.step(moves[j]);
  };
  sim::MappingEnv e(config.env);
  GoalActions goals(config.goals);
  for (std::size_t t = 0; t < moves.size(); t += static_cast<std::size_t>(config.stride)) {
    replay_to(e, t);
    const Outcome carry_on = finish_with_planner(e);  // the planner from this point, as the deviations restart it
    replay_to(e, t);
    goals.decide({e.knowledge(), e.agent(), e.rays()});
    const auto ranks = static_cast<int>(goals.goals().size());
    for (int k = 1; k < ranks; ++k) {
      if (k > 1) replay_to(e, t);
      goals.decide({e.knowledge(), e.agent(), e.rays()});
      goals.begin(k);
      while (!e.done()) {
        const std::optional<int> m = goals.next_move({e.knowledge(), e.agent(), e.rays()});
        if (!m) break;
        (void)e.step(*m);
      }
      const Outcome o = finish_with_planner(e);
      ++r.deviations;
      if (o.better_than(carry_on)) ++r.better_deviations;
      if (o.better_than(best)) {
        best = o;
        r.best_move = static_cast<int>(t);
        r.best_rank = k;
      }
    }
  }
  r.best_steps = best.steps;
  r.best_success = best.success;
  return r;
}

}  // namespace surveyor::rl
