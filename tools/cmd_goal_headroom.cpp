// surveyor goal-headroom: how much one goal-level decision other than the frontier planner's could save
// (rl::goal_headroom, measured with the true map: an analysis of the goal action space's potential, on
// training or tuning maps, not a planner).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/maps/map_set.hpp"
#include "common/rl/goal_headroom.hpp"
#include "common/util/atomic_file.hpp"
#include "tools/commands.hpp"

namespace surveyor::tools {
namespace {

struct HeadroomOptions {
  std::string maps;
  double target = 0.98;
  int max_steps = 400;
  int stride = 20;
  int goal_max_moves = 16;
  int limit = 0;
  int threads = 2;
  std::string json_out;
};

int run_headroom(const HeadroomOptions& o) {
  if (!(o.target > 0.0 && o.target <= 1.0))
    throw std::invalid_argument(fmt::format("goal-headroom: --target {} is outside (0, 1]", o.target));
  if (o.threads < 1 || o.threads > 64)
    throw std::invalid_argument(fmt::format("goal-headroom: --threads {} is outside 1..64", o.threads));
  if (o.limit < 0) throw std::invalid_argument(fmt::format("goal-headroom: --limit {} is < 0", o.limit));
  rl::HeadroomConfig config;
  config.env.target_exposure = o.target;
  config.env.max_steps = o.max_steps;
  config.stride = o.stride;
  config.goals.max_moves = o.goal_max_moves;
  rl::validate_headroom_config(config);
  maps::MapSet set = maps::read_nonempty_map_set(o.maps);
  if (o.limit > 0 && static_cast<std::size_t>(o.limit) < set.maps.size())
    set.maps.resize(static_cast<std::size_t>(o.limit));
  spdlog::info("goal headroom on {} maps of {} at target {:.0f}%: a deviation every {} planner moves, ranks 1-7",
               set.maps.size(), o.maps, 100 * o.target, o.stride);
  std::vector<rl::HeadroomRecord> records(set.maps.size());
  std::atomic<std::size_t> next{0}, done{0};
  const auto start = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (std::size_t i = next++; i < set.maps.size(); i = next++) {
      records[i] = rl::goal_headroom(set.maps[i], config);
      const std::size_t d = ++done;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "[goal-headroom] %zu/%zu maps  elapsed %.0fs  eta %.0fs\n", d, set.maps.size(), s,
                   s / static_cast<double>(d) * static_cast<double>(set.maps.size() - d));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(o.threads, static_cast<int>(set.maps.size())); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();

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
    const nlohmann::json j{{"maps", o.maps},
                           {"target", o.target},
                           {"stride", o.stride},
                           {"goal_max_moves", o.goal_max_moves},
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

}  // namespace

void add_goal_headroom_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<HeadroomOptions>();
  CLI::App* cmd = app.add_subcommand(
      "goal-headroom", "how many steps one goal decision other than the frontier planner's could save (true map)");
  cmd->add_option("--maps", o->maps, "map-set file (training or tuning maps)")->required();
  cmd->add_option("--target", o->target, "target exposure in (0, 1]")->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "step limit")->capture_default_str();
  cmd->add_option("--stride", o->stride, "planner moves between decision points")->capture_default_str();
  cmd->add_option("--goal-max-moves", o->goal_max_moves, "moves a deviation walks towards its goal at most")
      ->capture_default_str();
  cmd->add_option("--limit", o->limit, "use only the first N maps");
  cmd->add_option("--threads", o->threads, "worker threads")->capture_default_str();
  cmd->add_option("--json", o->json_out, "write per-map records and the summary");
  table.add(cmd, [o] { return run_headroom(*o); });
}

}  // namespace surveyor::tools
