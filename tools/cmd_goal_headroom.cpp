// surveyor goal-headroom: how much one goal-level decision other than the frontier planner's could save
// (rl::goal_headroom, measured with the true map: an analysis of the goal action space's potential, on
// training or tuning maps, not a planner).
// surveyor goal-labels: the same rollouts at the planner's own decision states, written as teacher labels
// (rl::goal_labels, common/rl/goal_label_file.hpp) for cloning the rollout-improved planner.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/maps/map_set.hpp"
#include "common/rl/goal_headroom.hpp"
#include "common/rl/goal_label_file.hpp"
#include "common/util/atomic_file.hpp"
#include "tools/commands.hpp"

namespace surveyor::tools {
namespace {

// What both commands' rollouts need: the maps, the task and how a goal decision is carried out.
struct RolloutOptions {
  std::string maps;
  double target = 0.98;
  int max_steps = 400;
  int goal_max_moves = 16;
  int limit = 0;
  int threads = 2;
};

void add_rollout_options(CLI::App* cmd, RolloutOptions& o, const std::string& maps_help) {
  cmd->add_option("--maps", o.maps, maps_help)->required();
  cmd->add_option("--target", o.target, "target exposure in (0, 1]")->capture_default_str();
  cmd->add_option("--max-steps", o.max_steps, "step limit")->capture_default_str();
  cmd->add_option("--goal-max-moves", o.goal_max_moves, "moves a decision walks towards its goal at most")
      ->capture_default_str();
  cmd->add_option("--limit", o.limit, "use only the first N maps");
  cmd->add_option("--threads", o.threads, "worker threads")->capture_default_str();
}

// Checks the options (messages start with `command`) and reads the maps.
maps::MapSet load_rollout_maps(const RolloutOptions& o, const std::string& command) {
  if (!(o.target > 0.0 && o.target <= 1.0))
    throw std::invalid_argument(fmt::format("{}: --target {} is outside (0, 1]", command, o.target));
  if (o.threads < 1 || o.threads > 64)
    throw std::invalid_argument(fmt::format("{}: --threads {} is outside 1..64", command, o.threads));
  if (o.limit < 0) throw std::invalid_argument(fmt::format("{}: --limit {} is < 0", command, o.limit));
  maps::MapSet set = maps::read_nonempty_map_set(o.maps);
  if (o.limit > 0 && static_cast<std::size_t>(o.limit) < set.maps.size())
    set.maps.resize(static_cast<std::size_t>(o.limit));
  return set;
}

// work(i) for i in [0, n) on `threads` threads, a progress line on stderr after each (progress(done) is its
// text before the timing). The first exception stops the other workers after their current item and is
// rethrown here.
void run_parallel(std::size_t n, int threads, const std::function<void(std::size_t)>& work,
                  const std::function<std::string(std::size_t)>& progress) {
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        work(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = n;
        return;
      }
      const std::size_t d = ++done;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "%s  elapsed %.0fs  eta %.0fs\n", progress(d).c_str(), s,
                   s / static_cast<double>(d) * static_cast<double>(n - d));
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < std::min<std::size_t>(static_cast<std::size_t>(threads), n); ++t)
    pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

struct HeadroomOptions {
  RolloutOptions rollout;
  int stride = 20;
  std::string json_out;
};

int run_headroom(const HeadroomOptions& o) {
  const RolloutOptions& ro = o.rollout;
  rl::HeadroomConfig config;
  config.env.target_exposure = ro.target;
  config.env.max_steps = ro.max_steps;
  config.stride = o.stride;
  config.goals.max_moves = ro.goal_max_moves;
  const maps::MapSet set = load_rollout_maps(ro, "goal-headroom");
  rl::validate_headroom_config(config);
  spdlog::info("goal headroom on {} maps of {} at target {:.0f}%: a deviation every {} planner moves, ranks 1-7",
               set.maps.size(), ro.maps, 100 * ro.target, o.stride);
  std::vector<rl::HeadroomRecord> records(set.maps.size());
  run_parallel(
      set.maps.size(), ro.threads, [&](std::size_t i) { records[i] = rl::goal_headroom(set.maps[i], config); },
      [&](std::size_t d) { return fmt::format("[goal-headroom] {}/{} maps", d, set.maps.size()); });

  int planner_successes = 0, improved = 0, rescued = 0;
  long deviations = 0, better = 0;
  double saved = 0.0;
  nlohmann::json per_map = nlohmann::json::array();
  for (const rl::HeadroomRecord& r : records) {
    planner_successes += r.planner_success ? 1 : 0;
    deviations += r.deviations;
    better += r.better_deviations;
    if (r.best_move >= 0) {
      ++improved;
      if (!r.planner_success) ++rescued;
      if (r.planner_success) saved += r.planner_steps - r.best_steps;
    }
    fmt::print("{}  planner {}{}  best deviation {}{} (move {}, rank {})  better deviations {} of {}\n", r.map_id,
               r.planner_steps, r.planner_success ? "" : " (failed)", r.best_steps, r.best_success ? "" : " (failed)",
               r.best_move, r.best_rank, r.better_deviations, r.deviations);
    per_map.push_back({{"map_id", r.map_id},
                       {"planner_steps", r.planner_steps},
                       {"planner_success", r.planner_success},
                       {"best_steps", r.best_steps},
                       {"best_success", r.best_success},
                       {"best_move", r.best_move},
                       {"best_rank", r.best_rank},
                       {"deviations", r.deviations},
                       {"better_deviations", r.better_deviations}});
  }
  const int n = static_cast<int>(records.size());
  const int kept = improved - rescued;  // maps the planner finished and a deviation finished faster
  fmt::print(
      "maps {}  planner success {}  one deviation saves steps on {} of {} finished maps (mean {:.1f} steps where it "
      "does)  rescues {} of {} failures  deviations better than the planner carrying on: {} of {} ({:.1f}%)\n",
      n, planner_successes, kept, planner_successes, kept > 0 ? saved / kept : 0.0, rescued, n - planner_successes,
      better, deviations, deviations > 0 ? 100.0 * static_cast<double>(better) / static_cast<double>(deviations) : 0.0);
  if (!o.json_out.empty()) {
    const nlohmann::json j{{"maps", ro.maps},
                           {"target", ro.target},
                           {"stride", o.stride},
                           {"goal_max_moves", ro.goal_max_moves},
                           {"records", per_map},
                           {"summary",
                            {{"maps", n},
                             {"planner_successes", planner_successes},
                             {"improved_finished", kept},
                             {"mean_steps_saved", kept > 0 ? saved / kept : 0.0},
                             {"rescued_failures", rescued},
                             {"deviations", deviations},
                             {"better_deviations", better}}}};
    write_file_atomically(o.json_out, j.dump(1) + "\n");
    spdlog::info("wrote {}", o.json_out);
  }
  return 0;
}

struct LabelOptions {
  RolloutOptions rollout;
  std::string out;
  int decision_stride = 4;
  int random_starts = 1;
  std::uint64_t seed = 1;
};

// Episode `episode` of map `index`: 0 starts at the map's start, k >= 1 at a free cell drawn from a
// splitmix64 stream of (seed, map, k), so a label run is reproducible and resumable per episode.
Cell episode_start(const Map& map, std::size_t index, int episode, std::uint64_t seed) {
  if (episode == 0) return map.start;
  std::vector<int> free;
  for (int i = 0; i < map.cell_count(); ++i)
    if (map.obstacle[static_cast<std::size_t>(i)] == 0) free.push_back(i);
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15U, kMix1 = 0xBF58476D1CE4E5B9U, kMix2 = 0x94D049BB133111EBU;
  const std::uint64_t map_key = index + 1, episode_key = static_cast<unsigned>(episode);
  std::uint64_t z = seed ^ (kGolden * map_key) ^ (kMix1 * episode_key);  // splitmix64's finaliser
  z = (z ^ (z >> 30U)) * kMix1;
  z = (z ^ (z >> 27U)) * kMix2;
  z ^= z >> 31U;
  const int cell = free[z % free.size()];
  return Cell{cell % map.width, cell / map.width};
}

int run_labels(const LabelOptions& o) {
  const RolloutOptions& ro = o.rollout;
  if (o.random_starts < 0 || o.random_starts > 1000)
    throw std::invalid_argument(fmt::format("goal-labels: --random-starts {} is outside 0..1000", o.random_starts));
  rl::GoalLabelConfig config;
  config.env.target_exposure = ro.target;
  config.env.max_steps = ro.max_steps;
  config.decision_stride = o.decision_stride;
  config.goals.max_moves = ro.goal_max_moves;
  const maps::MapSet set = load_rollout_maps(ro, "goal-labels");
  rl::validate_goal_label_config(config);

  // Resume: episodes already in the file are skipped; a line torn by a stop mid-write is cut off.
  std::set<std::pair<int, int>> done_episodes;
  std::size_t kept = 0;
  if (std::filesystem::exists(o.out)) {
    bool torn = false;
    const std::vector<rl::GoalLabelRecord> old = rl::read_goal_labels(o.out, true, &torn);
    rl::check_goal_label_maps(old, set.maps, o.out);
    rl::check_goal_label_settings(old, rl::goal_label_settings(config), o.out);
    for (const rl::GoalLabelRecord& r : old) done_episodes.emplace(r.map_index, r.episode);
    kept = old.size();
    if (torn) {
      std::string text;
      for (const rl::GoalLabelRecord& r : old) text += rl::goal_label_line(r) + "\n";
      write_file_atomically(o.out, text);
      spdlog::warn("{}: the last line was torn (a stopped run); cut it off", o.out);
    }
  }
  std::vector<std::pair<std::size_t, int>> todo;
  for (std::size_t m = 0; m < set.maps.size(); ++m)
    for (int e = 0; e <= o.random_starts; ++e)
      if (!done_episodes.contains({static_cast<int>(m), e})) todo.emplace_back(m, e);
  spdlog::info(
      "goal labels on {} maps of {} at target {:.0f}%: {} episodes per map (map start + {} random), every {} "
      "decision(s) labelled with ranks 0-7; {} episodes to do{}",
      set.maps.size(), ro.maps, 100 * ro.target, o.random_starts + 1, o.random_starts, o.decision_stride, todo.size(),
      kept > 0 ? fmt::format(", {} labels already in {}", kept, o.out) : "");
  std::ofstream out(o.out, std::ios::app | std::ios::binary);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot open for writing", o.out));
  const rl::GoalLabelSettings settings = rl::goal_label_settings(config);
  std::mutex write_mutex;
  std::atomic<std::size_t> labels{0};
  run_parallel(
      todo.size(), ro.threads,
      [&](std::size_t i) {
        const auto [m, e] = todo[i];
        const Map& map = set.maps[m];
        const int phase =
            static_cast<int>((m + static_cast<std::size_t>(e)) % static_cast<std::size_t>(o.decision_stride));
        const std::vector<rl::GoalLabel> got = rl::goal_labels(map, episode_start(map, m, e, o.seed), config, phase);
        std::string block;
        for (const rl::GoalLabel& l : got)
          block += rl::goal_label_line(rl::GoalLabelRecord{static_cast<int>(m), map.name, e, l, settings}) + "\n";
        const std::lock_guard<std::mutex> lock(write_mutex);  // whole episodes, so a resume skips whole ones
        out << block;
        out.flush();
        if (!out) throw std::runtime_error(fmt::format("{}: write failed", o.out));
        labels += got.size();
      },
      [&](std::size_t d) {
        return fmt::format("[goal-labels] {}/{} episodes  {} labels", d, todo.size(), labels.load());
      });
  spdlog::info("wrote {} labels ({} in all) to {}", labels.load(), kept + labels.load(), o.out);
  return 0;
}

}  // namespace

void add_goal_labels_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<LabelOptions>();
  CLI::App* cmd = app.add_subcommand(
      "goal-labels",
      "teacher labels for the goal action space: every rank's outcome at the planner's decisions (true map)");
  add_rollout_options(cmd, o->rollout, "map-set file (training maps)");
  cmd->add_option("--out", o->out, "label file (JSON lines; an existing one is resumed)")->required();
  cmd->add_option("--decision-stride", o->decision_stride, "label every Nth decision of an episode")
      ->capture_default_str();
  cmd->add_option("--random-starts", o->random_starts,
                  "episodes per map from seeded random free cells, besides the map's start")
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "seed of the random starts")->capture_default_str();
  table.add(cmd, [o] { return run_labels(*o); });
}

void add_goal_headroom_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<HeadroomOptions>();
  CLI::App* cmd = app.add_subcommand(
      "goal-headroom", "how many steps one goal decision other than the frontier planner's could save (true map)");
  add_rollout_options(cmd, o->rollout, "map-set file (training or tuning maps)");
  cmd->add_option("--stride", o->stride, "planner moves between decision points")->capture_default_str();
  cmd->add_option("--json", o->json_out, "write per-map records and the summary");
  table.add(cmd, [o] { return run_headroom(*o); });
}

}  // namespace surveyor::tools
