// surveyor tune-frontier: grid search of the cost-utility planner's form and lambda, crossed with the
// global-tour settings (cluster size, min gain; 0 = no tour), on a tuning map set (never on evaluation
// maps), ranked by success rate, then mean steps.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/maps/map_set.hpp"
#include "common/util/atomic_file.hpp"
#include "tools/commands.hpp"
#include "tools/eval_results.hpp"
#include "tools/eval_runner.hpp"
#include "tools/planner_factory.hpp"

namespace surveyor::tools {
namespace {

struct TuneOptions {
  std::string maps;
  double target = 0.98;
  int max_steps = 400;
  int limit = 0;
  int threads = 2;
  std::vector<double> linear_lambdas{0.5, 1, 2, 3, 4, 6, 8, 12};
  std::vector<double> exp_lambdas{0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.6};
  std::vector<double> rate_lambdas{0.5, 1, 2, 4, 8};
  std::vector<std::string> forms{"linear", "exp", "rate"};
  std::vector<int> tour_cluster_sizes{0};
  std::vector<int> tour_min_gains{1};
  bool all_cells = true;
  bool commit = false;
  int path_gain_top_k = 32;
  std::string json_out;
};

int run_tune(const TuneOptions& o) {
  if (!(o.target > 0.0 && o.target <= 1.0))
    throw std::invalid_argument(fmt::format("tune-frontier: --target {} is outside (0, 1]", o.target));
  maps::MapSet set = maps::read_map_set(o.maps);
  if (o.limit > 0 && static_cast<std::size_t>(o.limit) < set.maps.size())
    set.maps.resize(static_cast<std::size_t>(o.limit));
  if (set.maps.empty()) throw std::runtime_error(fmt::format("{}: map set holds no maps", o.maps));
  spdlog::info("tuning on {} maps of {} (kind {}, seed {}) at target {:.0f}%", set.maps.size(), o.maps, set.kind,
               set.seed, 100 * o.target);
  sim::EnvConfig env;
  env.target_exposure = o.target;
  env.max_steps = o.max_steps;

  for (const std::string& f : o.forms) {
    if (f != "linear" && f != "exp" && f != "rate")
      throw std::invalid_argument(fmt::format("tune-frontier: --forms '{}' is not one of: linear, exp, rate", f));
  }
  struct Trial {
    std::string form;
    double lambda;
    int tour_cluster_size;
    int tour_min_gain;
    EvalSummary summary;
  };
  std::vector<Trial> trials;
  int tour_size = 0;
  int tour_gain = 1;
  auto try_one = [&](const std::string& planner, const std::string& form, double lambda) {
    PlannerOptions p;
    p.name = planner;
    p.form = form;
    p.frontier.lambda = lambda;
    p.frontier.all_cells = o.all_cells;
    p.frontier.commit = o.commit;
    p.frontier.path_gain_top_k = o.path_gain_top_k;
    p.frontier.tour_cluster_size = tour_size;
    p.frontier.tour_min_gain = tour_gain;
    EvalRun run;
    run.episodes = run_on_maps(make_planner_factory(p), set.maps, env, o.threads, "");
    trials.push_back(Trial{planner == "nearest" ? "nearest" : form, lambda, tour_size, tour_gain, summarize(run)});
    const auto& s = trials.back().summary;
    fmt::print("{:<8} lambda {:>6.3f}  tour {:>3}/{:<3} success {:>6.2f}%  steps {:>6.1f} ({:.1f})\n",
               trials.back().form, lambda, tour_size, tour_gain, 100 * s.success_rate, s.mean_steps, s.std_steps);
    std::fflush(stdout);
  };
  try_one("nearest", "exp", 0.0);
  for (const int size : o.tour_cluster_sizes) {
    if (size < 0) throw std::invalid_argument(fmt::format("tune-frontier: --tour-cluster-sizes {} is < 0", size));
    for (const int gain : o.tour_min_gains) {
      if (gain < 1) throw std::invalid_argument(fmt::format("tune-frontier: --tour-min-gains {} is < 1", gain));
      if (size == 0 && gain != o.tour_min_gains.front()) continue;  // min gain means nothing without a tour
      tour_size = size;
      tour_gain = gain;
      for (const std::string& form : o.forms) {
        const auto& lambdas = form == "linear" ? o.linear_lambdas : form == "exp" ? o.exp_lambdas : o.rate_lambdas;
        for (const double l : lambdas) try_one("frontier", form, l);
      }
    }
  }

  if (trials.size() < 2) throw std::invalid_argument("tune-frontier: no trial left (empty --forms or lambda lists)");
  const auto best = std::min_element(trials.begin() + 1, trials.end(), [](const Trial& a, const Trial& b) {
    if (a.summary.success_rate != b.summary.success_rate) return a.summary.success_rate > b.summary.success_rate;
    return a.summary.mean_steps < b.summary.mean_steps;
  });
  fmt::print("best: form {} lambda {:g} tour {}/{}: success {:.2f}%, {:.1f} steps (nearest frontier: {:.1f})\n",
             best->form, best->lambda, best->tour_cluster_size, best->tour_min_gain, 100 * best->summary.success_rate,
             best->summary.mean_steps, trials[0].summary.mean_steps);
  if (!o.json_out.empty()) {
    nlohmann::json j;
    j["map_set"] = std::filesystem::path(o.maps).filename().string();
    j["kind"] = set.kind;
    j["seed"] = set.seed;
    j["maps"] = set.maps.size();
    j["target"] = o.target;
    j["best"] = {{"form", best->form},
                 {"lambda", best->lambda},
                 {"tour_cluster_size", best->tour_cluster_size},
                 {"tour_min_gain", best->tour_min_gain}};
    for (const auto& t : trials) {
      j["trials"].push_back({{"form", t.form},
                             {"lambda", t.lambda},
                             {"tour_cluster_size", t.tour_cluster_size},
                             {"tour_min_gain", t.tour_min_gain},
                             {"success_rate", t.summary.success_rate},
                             {"mean_steps", t.summary.mean_steps},
                             {"std_steps", t.summary.std_steps}});
    }
    write_file_atomically(o.json_out, j.dump(2));
  }
  return 0;
}

}  // namespace

void add_tune_frontier_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* cmd = app.add_subcommand("tune-frontier", "grid-search the cost-utility planner on tuning maps");
  cmd->add_option("--maps", o->maps, "tuning map-set file (keep it disjoint from evaluation sets)")->required();
  cmd->add_option("--target", o->target, "target exposure in (0, 1]")->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "step limit")->capture_default_str();
  cmd->add_option("--limit", o->limit, "use only the first N maps");
  cmd->add_option("--threads", o->threads, "worker threads")->capture_default_str();
  cmd->add_option("--linear-lambdas", o->linear_lambdas, "lambdas to try for the linear form");
  cmd->add_option("--exp-lambdas", o->exp_lambdas, "lambdas to try for the exp form");
  cmd->add_option("--rate-lambdas", o->rate_lambdas, "lambdas to try for the rate form");
  cmd->add_option("--forms", o->forms, "forms to try: linear, exp, rate")->capture_default_str();
  cmd->add_option("--tour-cluster-sizes", o->tour_cluster_sizes, "global-tour cluster sizes to try (0 = no tour)")
      ->capture_default_str();
  cmd->add_option("--tour-min-gains", o->tour_min_gains, "global-tour minimum cluster gains to try")
      ->capture_default_str();
  cmd->add_option("--path-gain-top-k", o->path_gain_top_k, "re-rank the K best goals by the gain along their path")
      ->capture_default_str();
  cmd->add_flag("--commit", o->commit, "keep a goal until reached or worthless");
  cmd->add_option("--all-cells", o->all_cells, "score every reachable known free cell, not only frontier cells")
      ->capture_default_str();
  cmd->add_option("--json", o->json_out, "write every trial and the best to this JSON file");
  table.add(cmd, [o] { return run_tune(*o); });
}

}  // namespace surveyor::tools
