// surveyor eval: run a planner over a map set (or compare saved runs, the paper's table).
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/maps/map_set.hpp"
#include "common/predict/probability_source.hpp"
#include "common/util/atomic_file.hpp"
#include "tools/commands.hpp"
#include "tools/eval_results.hpp"
#include "tools/eval_runner.hpp"
#include "tools/path_figure.hpp"
#include "tools/planner_factory.hpp"

namespace surveyor::tools {
namespace {

struct EvalOptions {
  std::string maps;
  PlannerOptions planner;
  double target = 0.98;
  int max_steps = 400;
  int limit = 0;
  int threads = 2;
  std::string json_out;
  std::string paths_dir;
  std::vector<std::string> compare;
};

int run_compare(const EvalOptions& o) {
  std::vector<EvalRun> runs;
  for (const auto& path : o.compare) runs.push_back(read_eval_run(path));
  fmt::print("{}", format_compare_table(compare_runs(runs)));
  return 0;
}

// What --predictor-service did: one line after the summary (also in the JSON, "predictor_service").
std::string format_service_line(const std::string& run, const predict::PredictionUseCounts& c) {
  std::string line = fmt::format(
      "{:<16} predictor service (run '{}'): {} requests, {} answered, {} timed out, {} error replies, {} not asked "
      "(backing off); {} of {} steps planned WITHOUT prediction",
      "", run, c.requests, c.answered, c.timeouts, c.errors, c.skipped, c.unpredicted_moves, c.moves);
  if (c.answered > 0) {
    line += c.min_model_version == c.max_model_version
                ? fmt::format("; model v{}", c.max_model_version)
                : fmt::format("; models v{}..v{}", c.min_model_version, c.max_model_version);
  }
  if (c.unpredicted_moves > 0) line += " (the service was down or late: see the warnings above)";
  return line;
}

int run_eval(const EvalOptions& o) {
  if (o.maps.empty()) throw std::invalid_argument("eval: --maps FILE is required (or --compare A.json B.json ...)");
  if (!(o.target > 0.0 && o.target <= 1.0))
    throw std::invalid_argument(fmt::format("eval: --target {} is outside (0, 1]", o.target));
  if (o.max_steps < 1) throw std::invalid_argument(fmt::format("eval: --max-steps {} must be >= 1", o.max_steps));
  if (o.threads < 1) throw std::invalid_argument(fmt::format("eval: --threads {} must be >= 1", o.threads));
  const auto use = std::make_shared<predict::PredictionUse>();
  const auto factory = make_planner_factory(o.planner, use);
  maps::MapSet set = maps::read_map_set(o.maps);
  if (o.limit > 0 && static_cast<std::size_t>(o.limit) < set.maps.size())
    set.maps.resize(static_cast<std::size_t>(o.limit));
  if (set.maps.empty()) throw std::runtime_error(fmt::format("{}: map set holds no maps", o.maps));

  sim::EnvConfig env;
  env.target_exposure = o.target;
  env.max_steps = o.max_steps;
  EvalRun run;
  run.planner_detail = factory()->name();
  // The compare table's row label: ppo runs say how they act (greedy, sampled, with the frontier fallback).
  // A ppo+pred checkpoint trained with the predictor as a prior (predictor_use: prior) runs as ppo+prior.
  run.planner =
      o.planner.name == "ppo+pred" && run.planner_detail.starts_with("ppo+prior(") ? "ppo+prior" : o.planner.name;
  if (o.planner.name == "ppo" || o.planner.name == "ppo+pred") run.planner += o.planner.sample ? "-sampled" : "-greedy";
  if (o.planner.fallback_after > 0) run.planner += "+fallback";
  // A cost-utility planner at another lambda gets its own row in the compare table (a ppo run's --lambda is its
  // fallback's).
  const bool policy = o.planner.name == "ppo" || o.planner.name == "ppo+pred";
  if (!policy && o.planner.frontier.lambda != planning::FrontierConfig{}.lambda)
    run.planner += fmt::format("-lambda{:g}", o.planner.frontier.lambda);
  // frontier+pred with δs other than the checkpoint's gets its own row in the compare table.
  // Through the service (its δs are always given) it is "frontier+pred-service".
  if (o.planner.predictor_service) {
    run.planner += "-service";
  } else if (o.planner.delta_free >= 0.0 || o.planner.delta_obstacle >= 0.0) {
    run.planner += "-delta";
  }
  run.map_set = std::filesystem::path(o.maps).filename().string();
  run.target = o.target;
  run.max_steps = o.max_steps;
  spdlog::info("eval {} on {} maps of {} at target {:.0f}%", run.planner_detail, set.maps.size(), o.maps,
               100 * o.target);
  run.episodes = run_on_maps(factory, set.maps, env, o.threads, run.planner);

  fmt::print("{}\n", format_summary_line(run, summarize(run)));
  nlohmann::json j = to_json(run);
  if (o.planner.predictor_service) {
    const predict::PredictionUseCounts c = use->counts();
    fmt::print("{}\n", format_service_line(predictor_run(o.planner), c));
    j["predictor_service"] = {{"run", predictor_run(o.planner)},
                              {"timeout_ms", o.planner.predictor_timeout_ms},
                              {"requests", c.requests},
                              {"answered", c.answered},
                              {"timeouts", c.timeouts},
                              {"errors", c.errors},
                              {"skipped", c.skipped},
                              {"moves", c.moves},
                              {"fallback_steps", c.unpredicted_moves},
                              {"min_model_version", c.min_model_version},
                              {"max_model_version", c.max_model_version}};
  }
  if (!o.json_out.empty()) {
    write_file_atomically(o.json_out, j.dump());
    spdlog::info("wrote {}", o.json_out);
  }
  if (!o.paths_dir.empty()) {
    std::filesystem::create_directories(o.paths_dir);
    for (std::size_t i = 0; i < run.episodes.size(); ++i) {
      const auto out = std::filesystem::path(o.paths_dir) / fmt::format("{:04d}_{}.png", i, run.planner);
      write_path_figure(set.maps[i], run.episodes[i], out);
    }
    spdlog::info("wrote {} path figures to {}", run.episodes.size(), o.paths_dir);
  }
  return 0;
}

}  // namespace

void add_eval_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand("eval", "run a planner on every map of a set, or compare saved runs");
  cmd->add_option("--maps", o->maps, "map-set file");
  add_planner_options(*cmd, o->planner);
  cmd->add_option("--target", o->target, "target exposure in (0, 1]")->capture_default_str();
  cmd->add_option("--max-steps", o->max_steps, "step limit of an episode")->capture_default_str();
  cmd->add_option("--limit", o->limit, "use only the first N maps (0 = all)");
  cmd->add_option("--threads", o->threads, "worker threads")->capture_default_str();
  cmd->add_option("--json", o->json_out, "write one record per map and a summary to this JSON file");
  cmd->add_option("--paths", o->paths_dir, "write a path figure (PNG) per episode into this folder");
  cmd->add_option(
      "--compare", o->compare,
      "print the paper-style table of saved runs (JSON files from --json; the baseline is the first frontier run)");
  table.add(cmd, [o] { return o->compare.empty() ? run_eval(*o) : run_compare(*o); });
}

}  // namespace surveyor::tools
