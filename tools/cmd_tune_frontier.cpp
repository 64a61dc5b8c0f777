// surveyor tune-frontier: grid search of the cost-utility planner's form and lambda, crossed with the
// global-tour settings (cluster size, min gain; 0 = no tour), the pocket bonus (bonus, radius; 0 = none),
// the end-game lambda (lambda, from exposure; < 0 = none), the lookahead (width, weight; 0 = none) and the
// re-planning hysteresis (switch margin; 0 = none), the return-walk cost (weight; 0 = none) and the started-room
// rule (factor, radius, min gain, max doors; factor 0 = none), on one or more tuning map sets (never on evaluation
// maps), ranked by success rate, then mean steps.
#include <algorithm>
#include <cstdio>
#include <ctime>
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
  std::vector<std::string> maps;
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
  std::vector<double> pocket_bonuses{0.0};
  std::vector<int> pocket_radii{6};
  std::vector<double> end_lambdas{0.1};
  std::vector<double> end_exposures{0.9};
  std::vector<int> lookahead_top_ks{4};
  std::vector<double> lookahead_weights{1.0};
  std::vector<double> switch_margins{0.0};
  std::vector<double> return_weights{0.0};
  std::vector<double> room_factors{0.0};
  std::vector<int> room_radii{6};
  std::vector<int> room_min_gains{4};
  std::vector<int> room_max_doors{2};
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
    fmt::print(
        "{:<8} lambda {:>6.3f}  tour {:>3}/{:<3} pocket {:>4.2f}/{:<2} end {:>6.3f}@{:.2f} look {:>2}x{:<4.2f} "
        "switch {:.2f}  return {:.2f}  rooms {:.2f}/{}/{}/{}  success {:>6.2f}%  steps {:>6.1f} ({:.1f})  exposure "
        "{:.2f}%  cpu {:.2f} "
        "ms/step\n",
        t.form, t.config.lambda, t.config.tour_cluster_size, t.config.tour_min_gain, t.config.pocket_bonus,
        t.config.pocket_radius, t.config.end_lambda, t.config.end_exposure, t.config.lookahead_top_k,
        t.config.lookahead_weight, t.config.switch_margin, t.config.return_weight, t.config.room_factor,
        t.config.room_radius, t.config.room_min_gain, t.config.room_max_doors, 100 * s.success_rate, s.mean_steps,
        s.std_steps, 100 * s.mean_final_exposure, t.cpu_ms_per_step);
    std::fflush(stdout);
  };
  for (const double b : o.pocket_bonuses) {
    if (!(b >= 0.0)) throw std::invalid_argument(fmt::format("tune-frontier: --pocket-bonuses {} is < 0", b));
  }
  for (const int r : o.pocket_radii) {
    if (r < 0) throw std::invalid_argument(fmt::format("tune-frontier: --pocket-radii {} is < 0", r));
  }
  for (const double e : o.end_exposures) {
    if (!(e >= 0.0 && e <= 1.0))
      throw std::invalid_argument(fmt::format("tune-frontier: --end-exposures {} is outside [0, 1]", e));
  }
  for (const int size : o.tour_cluster_sizes) {
    if (size < 0) throw std::invalid_argument(fmt::format("tune-frontier: --tour-cluster-sizes {} is < 0", size));
  }
  for (const int gain : o.tour_min_gains) {
    if (gain < 1) throw std::invalid_argument(fmt::format("tune-frontier: --tour-min-gains {} is < 1", gain));
  }
  for (const int top : o.lookahead_top_ks) {
    if (top < 0) throw std::invalid_argument(fmt::format("tune-frontier: --lookahead-top-ks {} is < 0", top));
  }
  for (const double w : o.lookahead_weights) {
    if (!(w >= 0.0)) throw std::invalid_argument(fmt::format("tune-frontier: --lookahead-weights {} is < 0", w));
  }
  for (const double m : o.switch_margins) {
    if (!(m >= 0.0)) throw std::invalid_argument(fmt::format("tune-frontier: --switch-margins {} is < 0", m));
  }
  for (const double w : o.return_weights) {
    if (!(w >= 0.0)) throw std::invalid_argument(fmt::format("tune-frontier: --return-weights {} is < 0", w));
  }
  for (const double f : o.room_factors) {
    if (!(f >= 0.0)) throw std::invalid_argument(fmt::format("tune-frontier: --room-factors {} is < 0", f));
  }
  for (const int r : o.room_radii) {
    if (r < 0) throw std::invalid_argument(fmt::format("tune-frontier: --room-radii {} is < 0", r));
  }
  for (const int g : o.room_min_gains) {
    if (g < 0) throw std::invalid_argument(fmt::format("tune-frontier: --room-min-gains {} is < 0", g));
  }
  for (const int d : o.room_max_doors) {
    if (d < 1) throw std::invalid_argument(fmt::format("tune-frontier: --room-max-doors {} is < 1", d));
  }
  if (o.nearest) try_one("nearest", "exp");
  const std::size_t first_frontier = trials.size();
  // The grid: every combination, less those where a setting means nothing (a tour's min gain without a
  // tour, a pocket radius without a bonus, ...): there only the first value of the list is kept.
  std::vector<planning::FrontierConfig> grid{c};
  auto expand = [&grid](const auto& values, auto apply) {
    std::vector<planning::FrontierConfig> next;
    for (const planning::FrontierConfig& g : grid) {
      for (std::size_t i = 0; i < values.size(); ++i) {
        planning::FrontierConfig n = g;
        if (apply(n, values[i]) || i == 0) next.push_back(n);
      }
    }
    grid = std::move(next);
  };
  // apply(config, value) sets the value and says whether it matters in that config.
  expand(o.tour_cluster_sizes, [](planning::FrontierConfig& f, int v) {
    f.tour_cluster_size = v;
    return true;
  });
  expand(o.tour_min_gains, [](planning::FrontierConfig& f, int v) {
    f.tour_min_gain = v;
    return f.tour_cluster_size > 0;
  });
  expand(o.pocket_bonuses, [](planning::FrontierConfig& f, double v) {
    f.pocket_bonus = v;
    return true;
  });
  expand(o.return_weights, [](planning::FrontierConfig& f, double v) {
    f.return_weight = v;
    return true;
  });
  expand(o.pocket_radii, [](planning::FrontierConfig& f, int v) {
    f.pocket_radius = v;
    return f.pocket_bonus > 0 || f.return_weight > 0;
  });
  expand(o.end_lambdas, [](planning::FrontierConfig& f, double v) {
    f.end_lambda = v;
    return true;
  });
  expand(o.end_exposures, [](planning::FrontierConfig& f, double v) {
    f.end_exposure = v;
    return f.end_lambda >= 0.0;
  });
  expand(o.lookahead_top_ks, [](planning::FrontierConfig& f, int v) {
    f.lookahead_top_k = v;
    return true;
  });
  expand(o.lookahead_weights, [](planning::FrontierConfig& f, double v) {
    f.lookahead_weight = v;
    return f.lookahead_top_k > 0;
  });
  expand(o.switch_margins, [](planning::FrontierConfig& f, double v) {
    f.switch_margin = v;
    return true;
  });
  expand(o.room_factors, [](planning::FrontierConfig& f, double v) {
    f.room_factor = v;
    return true;
  });
  expand(o.room_radii, [](planning::FrontierConfig& f, int v) {
    f.room_radius = v;
    return f.room_factor > 0;
  });
  expand(o.room_min_gains, [](planning::FrontierConfig& f, int v) {
    f.room_min_gain = v;
    return f.room_factor > 0;
  });
  expand(o.room_max_doors, [](planning::FrontierConfig& f, int v) {
    f.room_max_doors = v;
    return f.room_factor > 0;
  });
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
  fmt::print(
      "best: form {} lambda {:g} tour {}/{} pocket {:g}/{} end {:g}@{:g} lookahead {}x{:g} switch {:g} return {:g} "
      "rooms {:g}/{}/{}/{}: success {:.2f}%, {:.1f} steps{}\n",
      best->form, b.lambda, b.tour_cluster_size, b.tour_min_gain, b.pocket_bonus, b.pocket_radius, b.end_lambda,
      b.end_exposure, b.lookahead_top_k, b.lookahead_weight, b.switch_margin, b.return_weight, b.room_factor,
      b.room_radius, b.room_min_gain, b.room_max_doors, 100 * best->summary.success_rate, best->summary.mean_steps,
      o.nearest ? fmt::format(" (nearest frontier: {:.1f})", trials[0].summary.mean_steps) : std::string());
  auto settings = [](const Trial& t) {
    const planning::FrontierConfig& f = t.config;
    return nlohmann::json{{"form", t.form},
                          {"lambda", f.lambda},
                          {"tour_cluster_size", f.tour_cluster_size},
                          {"tour_min_gain", f.tour_min_gain},
                          {"pocket_bonus", f.pocket_bonus},
                          {"pocket_radius", f.pocket_radius},
                          {"end_lambda", f.end_lambda},
                          {"end_exposure", f.end_exposure},
                          {"lookahead_top_k", f.lookahead_top_k},
                          {"lookahead_weight", f.lookahead_weight},
                          {"switch_margin", f.switch_margin},
                          {"return_weight", f.return_weight},
                          {"room_factor", f.room_factor},
                          {"room_radius", f.room_radius},
                          {"room_min_gain", f.room_min_gain},
                          {"room_max_doors", f.room_max_doors}};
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
  cmd->add_option("--tour-cluster-sizes", o->tour_cluster_sizes, "global-tour cluster sizes to try (0 = no tour)")
      ->capture_default_str();
  cmd->add_option("--tour-min-gains", o->tour_min_gains, "global-tour minimum cluster gains to try")
      ->capture_default_str();
  cmd->add_option("--pocket-bonuses", o->pocket_bonuses, "pocket bonuses to try (0 = none)")->capture_default_str();
  cmd->add_option("--pocket-radii", o->pocket_radii, "pocket radii to try (steps from the agent)")
      ->capture_default_str();
  cmd->add_option("--end-lambdas", o->end_lambdas, "end-game lambdas to try (< 0 = no end game)")
      ->capture_default_str();
  cmd->add_option("--end-exposures", o->end_exposures, "known exposures at which the end-game lambda starts")
      ->capture_default_str();
  cmd->add_option("--lookahead-top-ks", o->lookahead_top_ks, "lookahead widths to try (0 = no lookahead)")
      ->capture_default_str();
  cmd->add_option("--lookahead-weights", o->lookahead_weights, "lookahead weights of the second goal to try")
      ->capture_default_str();
  cmd->add_option("--switch-margins", o->switch_margins,
                  "hysteresis margins to try (keep the previous goal unless beaten by this, relative; 0 = off)")
      ->capture_default_str();
  cmd->add_option("--return-weights", o->return_weights,
                  "return-walk cost weights to try (lookahead goals pay for the pocket cells they leave; 0 = off)")
      ->capture_default_str();
  cmd->add_option("--room-factors", o->room_factors,
                  "started-room factors to try (keep the goals in a started room while its best scores this much of "
                  "the best; 0 = off)")
      ->capture_default_str();
  cmd->add_option("--room-radii", o->room_radii, "rooms: steps within which a room seen into counts as started")
      ->capture_default_str();
  cmd->add_option("--room-min-gains", o->room_min_gains, "rooms: cells a started room's best goal must expose")
      ->capture_default_str();
  cmd->add_option("--room-max-doors", o->room_max_doors, "rooms: known doors above which a region is a hub")
      ->capture_default_str();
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
