// surveyor tune-frontier: grid search of the cost-utility planner's form and lambda, crossed with the
// global-tour settings (cluster size, min gain; 0 = no tour), the pocket bonus (bonus, radius; 0 = none),
// the end-game lambda (lambda, from exposure; < 0 = none), the lookahead (width, weight; 0 = none) and the
// re-planning hysteresis (switch margin; 0 = none), the return-walk cost (weight; 0 = none) and the started-room
// rule (factor, radius, min gain, max doors; factor 0 = none), on one or more tuning map sets (never on evaluation
// maps), ranked by success rate, then mean steps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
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
  std::vector<std::string> maps;
  double target = 0.98;
  int max_steps = 400;
  int limit = 0;
  int threads = 2;
  std::vector<double> linear_lambdas{0.5, 1, 2, 3, 4, 6, 8, 12};
  std::vector<double> exp_lambdas{0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.6};
  std::vector<double> rate_lambdas{0.5, 1, 2, 4, 8};
  std::vector<std::string> forms{"linear", "exp", "rate"};
  // Per frontier_knobs() entry, the values to cross (default: the planner's default alone).
  std::vector<std::vector<double>> knob_values = [] {
    std::vector<std::vector<double>> v;
    for (const FrontierKnob& k : frontier_knobs()) v.push_back({k.get(planning::FrontierConfig{})});
    return v;
  }();
  bool all_cells = true;
  bool commit = false;
  bool nearest = true;
  int path_gain_top_k = 32;
  std::string json_out;
};

int run_tune(const TuneOptions& o) {
  if (!(o.target > 0.0 && o.target <= 1.0))
    throw std::invalid_argument(fmt::format("tune-frontier: --target {} is outside (0, 1]", o.target));
  maps::MapSet set;
  std::string names;
  for (const std::string& file : o.maps) {
    maps::MapSet part = maps::read_map_set(file);
    if (set.maps.empty()) {
      set.kind = part.kind;
      set.seed = part.seed;
    }
    set.maps.insert(set.maps.end(), std::make_move_iterator(part.maps.begin()),
                    std::make_move_iterator(part.maps.end()));
    names += (names.empty() ? "" : " + ") + std::filesystem::path(file).filename().string();
  }
  if (o.limit > 0 && static_cast<std::size_t>(o.limit) < set.maps.size())
    set.maps.resize(static_cast<std::size_t>(o.limit));
  if (set.maps.empty()) throw std::runtime_error(fmt::format("{}: the map sets hold no maps", names));
  spdlog::info("tuning on {} maps of {} (kind {}, first seed {}) at target {:.0f}%", set.maps.size(), names, set.kind,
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
    planning::FrontierConfig config;
    EvalSummary summary;
    double cpu_ms_per_step;  // process CPU time (planner and simulator, all threads) per step
  };
  std::vector<Trial> trials;
  planning::FrontierConfig c;
  c.all_cells = o.all_cells;
  c.commit = o.commit;
  c.path_gain_top_k = o.path_gain_top_k;
  auto try_one = [&](const std::string& planner, const std::string& form) {
    PlannerOptions p;
    p.name = planner;
    p.form = form;
    p.frontier = c;
    EvalRun run;
    const std::clock_t cpu0 = std::clock();
    run.episodes = run_on_maps(make_planner_factory(p), set.maps, env, o.threads, "");
    const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    long steps = 0;
    for (const auto& e : run.episodes) steps += e.steps;
    trials.push_back(Trial{planner == "nearest" ? "nearest" : form, c, summarize(run),
                           steps > 0 ? 1e3 * cpu / static_cast<double>(steps) : 0.0});
    const Trial& t = trials.back();
    const auto& s = t.summary;
    std::string shown;
    for (std::size_t i = 0; i < frontier_knobs().size(); ++i) {
      const FrontierKnob& k = frontier_knobs()[i];
      if (o.knob_values[i].size() > 1 || k.get(t.config) != k.get(planning::FrontierConfig{}))
        shown += fmt::format("{} {:g}  ", k.key, k.get(t.config));
    }
    fmt::print(
        "{:<8} lambda {:>6.3f}  {}success {:>6.2f}%  steps {:>6.1f} ({:.1f})  exposure {:.2f}%  cpu {:.2f} ms/step\n",
        t.form, t.config.lambda, shown, 100 * s.success_rate, s.mean_steps, s.std_steps, 100 * s.mean_final_exposure,
        t.cpu_ms_per_step);
    std::fflush(stdout);
  };
  const std::vector<FrontierKnob>& knobs = frontier_knobs();
  for (std::size_t i = 0; i < knobs.size(); ++i) {
    const FrontierKnob& k = knobs[i];
    for (const double v : o.knob_values[i]) {
      if (!(v >= k.min && v <= k.max)) {
        throw std::invalid_argument(
            k.max == std::numeric_limits<double>::infinity()
                ? fmt::format("tune-frontier: --{} {} is < {}", k.plural, v, k.min)
                : fmt::format("tune-frontier: --{} {} is outside [{}, {}]", k.plural, v, k.min, k.max));
      }
      if (k.is_int() && v != std::round(v))
        throw std::invalid_argument(fmt::format("tune-frontier: --{} {} is not a whole number", k.plural, v));
    }
  }
  if (o.nearest) try_one("nearest", "exp");
  const std::size_t first_frontier = trials.size();
  // The grid: every combination, less those where a setting means nothing (a tour's min gain without a
  // tour, a pocket radius without a bonus, ...): there only the first value of the list is kept.
  std::vector<planning::FrontierConfig> grid{c};
  for (std::size_t i = 0; i < knobs.size(); ++i) {
    const FrontierKnob& k = knobs[i];
    const std::vector<double>& values = o.knob_values[i];
    std::vector<planning::FrontierConfig> next;
    for (const planning::FrontierConfig& g : grid) {
      for (std::size_t v = 0; v < values.size(); ++v) {
        planning::FrontierConfig n = g;
        k.set(n, values[v]);
        if (v == 0 || k.matters == nullptr || k.matters(n)) next.push_back(n);
      }
    }
    grid = std::move(next);
  }
  for (const planning::FrontierConfig& g : grid) {
    for (const std::string& form : o.forms) {
      const auto& lambdas = form == "linear" ? o.linear_lambdas : form == "exp" ? o.exp_lambdas : o.rate_lambdas;
      for (const double l : lambdas) {
        c = g;
        c.lambda = l;
        try_one("frontier", form);
      }
    }
  }

  if (trials.size() == first_frontier)
    throw std::invalid_argument("tune-frontier: no trial left (empty --forms, lambda or setting lists)");
  const auto best = std::min_element(trials.begin() + static_cast<std::ptrdiff_t>(first_frontier), trials.end(),
                                     [](const Trial& a, const Trial& b) {
                                       if (a.summary.success_rate != b.summary.success_rate)
                                         return a.summary.success_rate > b.summary.success_rate;
                                       return a.summary.mean_steps < b.summary.mean_steps;
                                     });
  const planning::FrontierConfig& b = best->config;
  std::string best_knobs;
  for (const FrontierKnob& k : knobs) best_knobs += fmt::format(" {} {:g}", k.key, k.get(b));
  fmt::print("best: form {} lambda {:g}{}: success {:.2f}%, {:.1f} steps{}\n", best->form, b.lambda, best_knobs,
             100 * best->summary.success_rate, best->summary.mean_steps,
             o.nearest ? fmt::format(" (nearest frontier: {:.1f})", trials[0].summary.mean_steps) : std::string());
  auto settings = [](const Trial& t) {
    const planning::FrontierConfig& f = t.config;
    nlohmann::json j{{"form", t.form}, {"lambda", f.lambda}};
    for (const FrontierKnob& k : frontier_knobs()) {
      std::visit([&](auto field) { j[k.key] = f.*field; }, k.field);
    }
    return j;
  };
  if (!o.json_out.empty()) {
    nlohmann::json j;
    j["map_sets"] = o.maps;
    j["kind"] = set.kind;
    j["maps"] = set.maps.size();
    j["target"] = o.target;
    j["best"] = settings(*best);
    for (const auto& t : trials) {
      nlohmann::json r = settings(t);
      r["success_rate"] = t.summary.success_rate;
      r["mean_steps"] = t.summary.mean_steps;
      r["std_steps"] = t.summary.std_steps;
      r["mean_final_exposure"] = t.summary.mean_final_exposure;
      r["cpu_ms_per_step"] = t.cpu_ms_per_step;
      j["trials"].push_back(r);
    }
    write_file_atomically(o.json_out, j.dump(2));
  }
  return 0;
}

}  // namespace

void add_tune_frontier_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* cmd = app.add_subcommand("tune-frontier", "grid-search the cost-utility planner on tuning maps");
  cmd->add_option("--maps", o->maps, "tuning map-set files, used together (keep them disjoint from evaluation sets)")
      ->required();
  cmd->add_option("--target", o->target, "target exposure in (0, 1]")->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "step limit")->capture_default_str();
  cmd->add_option("--limit", o->limit, "use only the first N maps (of all the sets, in order)");
  cmd->add_option("--threads", o->threads, "worker threads")->capture_default_str();
  cmd->add_option("--linear-lambdas", o->linear_lambdas, "lambdas to try for the linear form");
  cmd->add_option("--exp-lambdas", o->exp_lambdas, "lambdas to try for the exp form");
  cmd->add_option("--rate-lambdas", o->rate_lambdas, "lambdas to try for the rate form");
  cmd->add_option("--forms", o->forms, "forms to try: linear, exp, rate")->capture_default_str();
  for (std::size_t i = 0; i < frontier_knobs().size(); ++i) {
    const FrontierKnob& k = frontier_knobs()[i];
    cmd->add_option("--" + k.plural, o->knob_values[i], fmt::format("values of eval's --{} to try", k.option))
        ->capture_default_str()
        ->type_name(k.is_int() ? "INT" : "FLOAT");
  }
  cmd->add_option("--path-gain-top-k", o->path_gain_top_k, "re-rank the K best goals by the gain along their path")
      ->capture_default_str();
  cmd->add_flag("--commit", o->commit, "keep a goal until reached or worthless");
  cmd->add_option("--nearest", o->nearest, "run nearest frontier first, as the reference row")->capture_default_str();
  cmd->add_option("--all-cells", o->all_cells, "score every reachable known free cell, not only frontier cells")
      ->capture_default_str();
  cmd->add_option("--json", o->json_out, "write every trial and the best to this JSON file");
  table.add(cmd, [o] { return run_tune(*o); });
}

}  // namespace surveyor::tools
