#include "common/rl/goal_headroom.hpp"

#include <cstdint>
#include <span>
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
Outcome finish_with_planner(sim::MappingEnv& env, std::vector<std::uint8_t>* moves = nullptr) {
  planning::FrontierPlanner planner(planning::FrontierConfig{});
  while (!env.done()) {
    const std::optional<int> a = planner.act({env.knowledge(), env.agent(), env.rays()});
    if (!a) break;
    if (moves != nullptr) moves->push_back(static_cast<std::uint8_t>(*a));
    (void)env.step(*a);
  }
  return Outcome{env.steps(), env.exposure() >= env.config().target_exposure};
}

// Carries out decision `rank` at env's current state, then lets the planner finish the episode.
Outcome deviate_and_finish(sim::MappingEnv& env, GoalActions& goals, int rank) {
  goals.decide({env.knowledge(), env.agent(), env.rays()});
  goals.begin(rank);
  while (!env.done()) {
    const std::optional<int> m = goals.next_move({env.knowledge(), env.agent(), env.rays()});
    if (!m) break;
    (void)env.step(*m);
  }
  return finish_with_planner(env);
}

void replay(sim::MappingEnv& env, const Map& map, Cell start, std::span<const std::uint8_t> moves) {
  env.reset(map, start);
  for (const std::uint8_t m : moves) (void)env.step(m);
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
  std::vector<std::uint8_t> moves;
  const Outcome planner = finish_with_planner(env, &moves);
  r.planner_steps = planner.steps;
  r.planner_success = planner.success;
  Outcome best = planner;
  auto replay_to = [&](sim::MappingEnv& e, std::size_t t) { replay(e, map, map.start, std::span(moves).first(t)); };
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
      const Outcome o = deviate_and_finish(e, goals, k);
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

void validate_goal_label_config(const GoalLabelConfig& config) {
  if (config.decision_stride < 1) {
    throw std::invalid_argument(fmt::format("goal labels: decision_stride {} must be >= 1", config.decision_stride));
  }
  if (config.goals.max_moves < 1)
    throw std::invalid_argument(fmt::format("goal labels: goal max_moves {} must be >= 1", config.goals.max_moves));
  sim::validate_env_config(config.env);
}

std::vector<GoalLabel> goal_labels(const Map& map, Cell start, const GoalLabelConfig& config, int phase) {
  validate_goal_label_config(config);
  if (phase < 0 || phase >= config.decision_stride) {
    throw std::invalid_argument(
        fmt::format("goal labels: phase {} is outside 0..{}", phase, config.decision_stride - 1));
  }
  // The episode that always follows the planner, with the moves at which its decisions begin.
  sim::MappingEnv env(config.env);
  env.reset(map, start);
  GoalActions follow(config.goals);
  std::vector<std::uint8_t> moves;
  std::vector<std::size_t> decision_moves;
  for (int decision = 0; !env.done(); ++decision) {
    follow.decide({env.knowledge(), env.agent(), env.rays()});
    if (!follow.has_goals()) break;
    if (decision % config.decision_stride == phase) decision_moves.push_back(moves.size());
    follow.begin(0);
    while (!env.done()) {
      const std::optional<int> m = follow.next_move({env.knowledge(), env.agent(), env.rays()});
      if (!m) break;
      moves.push_back(static_cast<std::uint8_t>(*m));
      (void)env.step(*m);
    }
  }
  std::vector<GoalLabel> labels;
  labels.reserve(decision_moves.size());
  GoalActions goals(config.goals);
  for (const std::size_t t : decision_moves) {
    GoalLabel label;
    label.start_cell = start.y * map.width + start.x;
    label.moves.assign(moves.begin(), moves.begin() + static_cast<std::ptrdiff_t>(t));
    for (int k = 0; k < kGoalActions; ++k) {
      replay(env, map, start, label.moves);
      const Outcome o = deviate_and_finish(env, goals, k);
      label.outcomes[static_cast<std::size_t>(k)] = GoalOutcome{o.steps, o.success, static_cast<float>(env.exposure())};
    }
    labels.push_back(std::move(label));
  }
  return labels;
}

}  // namespace surveyor::rl
