#include "common/rl/vec_env.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "common/planning/episode.hpp"

namespace surveyor::rl {

VecEnv::VecEnv(const VecEnvConfig& config, const std::vector<Map>& maps)
    : config_(config), maps_(&maps), rng_state_(config.seed) {
  if (maps.empty()) throw std::invalid_argument("VecEnv: no maps to train on");
  if (config.num_envs < 1)
    throw std::invalid_argument(fmt::format("VecEnv: num_envs = {} must be >= 1", config.num_envs));
  sim::validate_env_config(config.env);
  sim::validate_observation_config(config.observation);
  const EndgameStarts& eg = config.endgame;
  if (!(eg.fraction >= 0.0 && eg.fraction <= 1.0))
    throw std::invalid_argument(fmt::format("VecEnv: endgame fraction {} is outside [0, 1]", eg.fraction));
  if (eg.fraction > 0.0) {
    if (!eg.teacher) throw std::invalid_argument("VecEnv: endgame starts need a teacher");
    if (!(eg.min_exposure > 0.0 && eg.min_exposure <= eg.max_exposure && eg.max_exposure < 1.0))
      throw std::invalid_argument(fmt::format("VecEnv: endgame exposures [{}, {}] must satisfy 0 < min <= max < 1",
                                              eg.min_exposure, eg.max_exposure));
  }
  teacher_moves_.resize(maps.size());
  const auto n = static_cast<std::size_t>(config.num_envs);
  for (std::size_t i = 0; i < n; ++i) envs_.push_back(std::make_unique<sim::MappingEnv>(config.env));
  returns_.assign(n, 0.0F);
  episodes_.resize(n);
  observations_.assign(n * static_cast<std::size_t>(observation_size()), 0);
  if (config.threads < 1) throw std::invalid_argument(fmt::format("VecEnv: threads = {} must be >= 1", config.threads));
  pool_ = std::make_unique<nn::ThreadPool>(config.threads);
  scratch_.assign(static_cast<std::size_t>(config.threads),
                  std::vector<std::uint8_t>(config.observation.scratch_bytes()));
  results_.resize(n);
  moves_.assign(n, 1);
  validate_goal_action_config(config.goal_actions);
  const int goal_channels = config.goal_actions.enabled() ? kGoalActions : 0;
  if (config.observation.goal_channels != goal_channels) {
    throw std::invalid_argument(fmt::format("VecEnv: observation goal_channels = {} must be {} {} goal actions",
                                            config.observation.goal_channels, goal_channels,
                                            config.goal_actions.enabled() ? "with" : "without"));
  }
  if (config.goal_actions.enabled()) {
    if (config.hint_planner)
      throw std::invalid_argument(
          "VecEnv: goal actions take no hint planner (the hint is action 0, the planner's goal)");
    for (std::size_t i = 0; i < n; ++i) goals_.push_back(std::make_unique<GoalActions>(config.goal_actions));
    hints_.assign(n, kNoHint);
  }
  if (config.prediction) {
    if (!config.goal_actions.enabled())
      throw std::invalid_argument("VecEnv: prediction in the loop needs goal actions (goal_max_moves > 0)");
    if (eg.fraction > 0.0) throw std::invalid_argument("VecEnv: prediction in the loop takes no end-game starts");
    for (std::size_t i = 0; i < n; ++i) {
      views_.push_back(config.prediction());
      if (!views_.back()) throw std::invalid_argument("VecEnv: the prediction factory made no view");
    }
    if (!config.prediction_as_prior) {  // the exposure with prediction is kept with map prediction only
      decided_.assign(n, 0);
      exposures_.assign(n, 0.0);
      predicted_.assign(n, 0);
    }
  } else if (config.prediction_as_prior) {
    throw std::invalid_argument("VecEnv: prediction_as_prior needs a prediction factory");
  }
  if (config.hint_planner) {
    for (std::size_t i = 0; i < n; ++i) hinters_.push_back(config.hint_planner());
    hints_.assign(n, kNoHint);
  }
  if (config.random_start) {
    free_cells_.resize(maps.size());
    for (std::size_t m = 0; m < maps.size(); ++m) {
      for (int i = 0; i < maps[m].cell_count(); ++i) {
        if (maps[m].obstacle[static_cast<std::size_t>(i)] == 0) free_cells_[m].push_back(i);
      }
    }
  }
  for (int i = 0; i < config.num_envs; ++i) begin_episode(i);
}

std::uint64_t VecEnv::next_random() {
  // splitmix64: tiny, fast, and the same on every platform and standard library.
  std::uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double VecEnv::next_unit() { return static_cast<double>(next_random() >> 11) * 0x1.0p-53; }

VecEnvSnapshot VecEnv::snapshot() const { return VecEnvSnapshot{rng_state_, episodes_}; }

void VecEnv::restore(const VecEnvSnapshot& snapshot) {
  if (snapshot.envs.size() != envs_.size()) {
    throw std::invalid_argument(
        fmt::format("VecEnv::restore: snapshot has {} envs, this VecEnv {}", snapshot.envs.size(), envs_.size()));
  }
  for (std::size_t i = 0; i < envs_.size(); ++i) {
    const EnvSnapshot& e = snapshot.envs[i];
    if (e.map_index < 0 || static_cast<std::size_t>(e.map_index) >= maps_->size()) {
      throw std::invalid_argument(
          fmt::format("VecEnv::restore: env {} map_index {} outside [0, {})", i, e.map_index, maps_->size()));
    }
    const Map& map = (*maps_)[static_cast<std::size_t>(e.map_index)];
    if (e.start_cell < 0 || e.start_cell >= map.cell_count() ||
        map.obstacle[static_cast<std::size_t>(e.start_cell)] != 0) {
      throw std::invalid_argument(fmt::format("VecEnv::restore: env {} start_cell {} is not a free cell of map {}", i,
                                              e.start_cell, e.map_index));
    }
    start_episode(static_cast<int>(i), static_cast<std::size_t>(e.map_index), e.start_cell);
    sim::MappingEnv& env = *envs_[i];
    hint(static_cast<int>(i));
    for (std::size_t t = 0; t < e.actions.size(); ++t) {
      if (e.actions[t] >= 8)
        throw std::invalid_argument(fmt::format("VecEnv::restore: env {} action {} is {}", i, t, e.actions[t]));
      if (ended(i))
        throw std::invalid_argument(fmt::format("VecEnv::restore: env {} episode ended before action {}", i, t));
      returns_[i] += with_prediction(i, env.step(e.actions[t])).reward;
      if (!ended(i)) hint(static_cast<int>(i));
    }
    if (ended(i)) throw std::invalid_argument(fmt::format("VecEnv::restore: env {} episode has already ended", i));
    episodes_[i].actions = e.actions;
    episodes_[i].endgame = e.endgame;
    encode(static_cast<int>(i));
  }
  rng_state_ = snapshot.rng_state;
}

void VecEnv::begin_episode(int i) {
  // A start that already meets the target (a tiny map, or a predictor that decides that much from the first
  // sweep) would be a zero-length episode: draw again, but not for ever.
  constexpr int kMaxDraws = 1000;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    if (config_.endgame.fraction > 0.0 && next_unit() < config_.endgame.fraction) {
      begin_endgame_episode(i);
      return;
    }
    const std::size_t m = next_random() % maps_->size();
    const Map& map = (*maps_)[m];
    int start = map.start.y * map.width + map.start.x;
    if (config_.random_start) {
      const auto& cells = free_cells_[m];
      start = cells[next_random() % cells.size()];
    }
    start_episode(i, m, start);
    if (!ended(static_cast<std::size_t>(i))) {
      encode(i);
      hint(i);
      return;
    }
  }
  throw std::runtime_error(fmt::format(
      "VecEnv: {} episode starts in a row already met the target exposure {}{}", kMaxDraws, config_.env.target_exposure,
      !map_prediction() ? " (the maps are too small for it)"
                        : " with prediction (the predictor decides that much from the first sensor sweep: raise its "
                          "deltas or the target)"));
}

bool VecEnv::ended(std::size_t i) const { return envs_[i]->done() || (!predicted_.empty() && predicted_[i] != 0); }

const sim::KnowledgeMap& VecEnv::planning_knowledge(std::size_t i) {
  const sim::MappingEnv& env = *envs_[i];
  return !map_prediction() ? env.knowledge() : views_[i]->planning_map(env.knowledge(), env.agent());
}

planning::PlannerInput VecEnv::goal_input(std::size_t i) {
  const sim::MappingEnv& env = *envs_[i];
  if (!config_.prediction_as_prior) return {planning_knowledge(i), env.agent(), env.rays()};
  return {env.knowledge(), env.agent(), env.rays(), views_[i]->obstacle_blockers(env.knowledge())};
}

sim::StepResult VecEnv::with_prediction(std::size_t i, sim::StepResult r) {
  if (!map_prediction()) return r;
  const sim::MappingEnv& env = *envs_[i];
  const planning::MapScore score = planning::score_map(env.truth(), views_[i]->synthesized(env.knowledge()));
  const double exposure = score.building_cells > 0 ? static_cast<double>(score.decided) / score.building_cells : 0.0;
  r.newly_exposed = std::max(0, score.decided - decided_[i]);
  decided_[i] = score.decided;
  exposures_[i] = exposure;
  r.reward = sim::step_reward(config_.env, r.collided, r.newly_exposed, exposure, score.building_cells);
  r.success = r.success || exposure >= config_.env.target_exposure;
  r.done = r.done || r.success;
  predicted_[i] = r.success ? 1 : 0;
  return r;
}

const std::vector<std::uint8_t>& VecEnv::teacher_moves(std::size_t map_index) {
  auto& cached = teacher_moves_[map_index];
  if (!cached) cached = config_.endgame.teacher((*maps_)[map_index]);
  return *cached;
}

void VecEnv::begin_endgame_episode(int i) {
  const auto k = static_cast<std::size_t>(i);
  const std::size_t m = next_random() % maps_->size();
  const Map& map = (*maps_)[m];
  const EndgameStarts& eg = config_.endgame;
  const double level = eg.min_exposure + (eg.max_exposure - eg.min_exposure) * next_unit();
  const std::vector<std::uint8_t>& moves = teacher_moves(m);
  const int start = map.start.y * map.width + map.start.x;
  // Replays the first `count` teacher moves, stopping at the level; false if a move ended the episode.
  // The hint planner follows the teacher's states as restore() replays them.
  auto replay = [&](std::size_t count) {
    start_episode(i, m, start);
    sim::MappingEnv& env = *envs_[k];
    if (env.done()) return true;
    hint(i);
    for (std::size_t t = 0; t < count && env.exposure() < level; ++t) {
      if (moves[t] >= 8)
        throw std::invalid_argument(fmt::format("VecEnv: the endgame teacher's move {} is {}", t, moves[t]));
      (void)env.step(moves[t]);
      episodes_[k].actions.push_back(moves[t]);
      if (env.done()) return false;
      hint(i);
    }
    return true;
  };
  // A move that ends the episode (the target, or the step limit) is not taken: the deterministic replay of
  // one move fewer is the state just before it.
  if (!replay(moves.size())) (void)replay(episodes_[k].actions.size() - 1);
  episodes_[k].endgame = true;
  returns_[k] = 0.0F;
  if (envs_[k]->done()) {  // the start cell alone ends it (a tiny map): draw again
    begin_episode(i);
    return;
  }
  encode(i);
}

void VecEnv::start_episode(int i, std::size_t map_index, int start_cell) {
  const Map& map = (*maps_)[map_index];
  const auto k = static_cast<std::size_t>(i);
  const sim::StepResult first = envs_[k]->reset(map, Cell{start_cell % map.width, start_cell / map.width});
  if (!hinters_.empty()) hinters_[k]->reset();
  if (!views_.empty()) {
    views_[k]->reset();
    if (map_prediction()) {
      decided_[k] = 0;
      (void)with_prediction(k, first);
    }
  }
  returns_[k] = 0.0F;
  episodes_[k] = EnvSnapshot{static_cast<int>(map_index), start_cell, {}};
}

void VecEnv::encode(int i, int worker) {
  const auto k = static_cast<std::size_t>(i);
  const auto size = static_cast<std::size_t>(observation_size());
  const sim::MappingEnv& env = *envs_[k];
  std::span<const std::vector<int>> paths;
  const planning::PlannerInput input = goal_input(k);  // its knowledge: what env k is shown
  if (!goals_.empty()) {
    GoalActions& g = *goals_[k];
    g.decide(input);
    paths = g.goal_paths();
    hints_[k] = g.has_goals() ? 0 : kNoHint;
  }
  sim::encode_observation(input.knowledge, env.agent(), config_.observation,
                          std::span(observations_).subspan(k * size, size), scratch_[static_cast<std::size_t>(worker)],
                          paths);
}

sim::StepResult VecEnv::step_goal(std::size_t i, int action) {
  sim::MappingEnv& env = *envs_[i];
  GoalActions& g = *goals_[i];
  g.begin(action);
  sim::StepResult total;
  bool moved = false;
  while (std::optional<int> move = g.next_move(goal_input(i))) {
    const sim::StepResult r = with_prediction(i, env.step(*move));
    episodes_[i].actions.push_back(static_cast<std::uint8_t>(*move));
    total.reward += r.reward;
    total.newly_exposed += r.newly_exposed;
    total.collided = total.collided || r.collided;
    total.done = r.done;
    total.success = r.success;
    moved = true;
    if (r.done) break;
  }
  if (!moved) {
    // No goal: nothing reachable is left to expose, so no decision can help; a move (refused if it meets a
    // wall) lets the episode run to its step limit as a planner's would. With prediction the synthesised map
    // may have closed a way the observation leaves open: the cost-utility planner on the observation moves.
    int move = 0;
    if (map_prediction()) {
      planning::FrontierPlanner fallback(config_.goal_actions.ranking);
      move = fallback.act({env.knowledge(), env.agent(), env.rays()}).value_or(0);
    }
    total = with_prediction(i, env.step(move));
    episodes_[i].actions.push_back(static_cast<std::uint8_t>(move));
  }
  return total;
}

void VecEnv::hint(int i) {
  if (hinters_.empty()) return;
  const auto k = static_cast<std::size_t>(i);
  const sim::MappingEnv& env = *envs_[k];
  const std::optional<int> a = hinters_[k]->act({env.knowledge(), env.agent(), env.rays()});
  hints_[k] = a ? static_cast<std::uint8_t>(*a) : kNoHint;
}

void VecEnv::step(std::span<const int> actions, std::span<float> rewards, std::span<float> dones,
                  std::vector<EpisodeStats>& finished) {
  const auto n = static_cast<std::size_t>(config_.num_envs);
  if (actions.size() != n || rewards.size() != n || dones.size() != n) {
    throw std::invalid_argument(fmt::format("VecEnv::step: spans must hold num_envs = {} entries", n));
  }
  // Each env's step, image and hint depend on that env alone, so they run in parallel; episode ends draw
  // from the shared map / start stream and run after, in env order, so the result is the same for any
  // thread count.
  pool_->parallel_for(static_cast<int>(n), [&](int task, int worker) {
    const auto i = static_cast<std::size_t>(task);
    if (goals_.empty()) {
      results_[i] = envs_[i]->step(actions[i]);
    } else {
      const std::size_t before = episodes_[i].actions.size();
      results_[i] = step_goal(i, actions[i]);
      moves_[i] = static_cast<std::uint16_t>(episodes_[i].actions.size() - before);
    }
    if (!results_[i].done) {
      encode(task, worker);
      hint(task);
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    const sim::StepResult& r = results_[i];
    if (goals_.empty()) episodes_[i].actions.push_back(static_cast<std::uint8_t>(actions[i]));
    rewards[i] = r.reward;
    dones[i] = r.done ? 1.0F : 0.0F;
    returns_[i] += r.reward;
    if (r.done) {
      const sim::MappingEnv& env = *envs_[i];
      const double exposure = !map_prediction() ? env.exposure() : exposures_[i];
      if (!episodes_[i].endgame)
        finished.push_back(EpisodeStats{returns_[i], env.steps(), static_cast<float>(exposure), r.success});
      begin_episode(static_cast<int>(i));
    }
  }
}

}  // namespace surveyor::rl
