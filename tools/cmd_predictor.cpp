// The map predictor's commands:
//   surveyor train-predictor --maps FILE --out RUN_DIR [--config FILE] [--key=value ...] [--resume CKPT]
//   surveyor eval-predictor --maps FILE --checkpoint FILE [--json OUT] [--levels 0.25,0.5,0.75]
//   surveyor tune-predictor --maps FILE --checkpoint FILE --out FILE [--target-precision P]
//   surveyor tune-predictor --planning --maps FILE --checkpoint FILE [--target T] [--min-map-accuracy A]
//                           [--delta-free-grid LIST] [--delta-obstacle-grid LIST] [--limit N] [--json OUT]
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/maps/map_set.hpp"
#include "common/models/model_io.hpp"
#include "common/predict/evaluate.hpp"
#include "common/util/atomic_file.hpp"
#include "learner/predictor_trainer.hpp"
#include "tools/commands.hpp"
#include "tools/eval_results.hpp"
#include "tools/eval_runner.hpp"
#include "tools/planner_factory.hpp"

namespace surveyor::tools {
namespace {

maps::MapSet read_maps(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("--maps FILE is required");
  return maps::read_nonempty_map_set(path);
}

std::string maps_label(const std::string& path, const maps::MapSet& set) {
  return fmt::format("{} (kind {}, seed {}, {} maps)", std::filesystem::path(path).filename().string(), set.kind,
                     set.seed, set.maps.size());
}

struct TrainOptions {
  std::string maps;
  std::string out;
  std::string config_file;
  std::string resume;
  bool help_config = false;
};

int run_train(CLI::App& cmd, const TrainOptions& o) {
  learner::PredictorTrainConfig config;
  ConfigTable table = learner::predictor_train_config_table(config);
  if (o.help_config) {
    fmt::print("predictor training config fields (set in --config FILE or as --key=value):\n{}", table.help());
    return 0;
  }
  if (o.out.empty()) throw std::invalid_argument("train-predictor: --out RUN_DIR is required");
  if (!o.resume.empty()) {  // continue with the checkpoint's config; --config and --key=value still override
    const auto metadata = nn::read_checkpoint_metadata(o.resume);
    const auto it = metadata.find("predictor.train_config");
    if (it == metadata.end()) throw std::runtime_error(fmt::format("{}: no predictor.train_config", o.resume));
    table.load_json(nlohmann::json::parse(it->second), o.resume + ": predictor.train_config");
  }
  if (!o.config_file.empty()) table.load_file(o.config_file);
  for (const std::string& extra : cmd.remaining()) {
    if (extra.rfind("--", 0) != 0)
      throw std::invalid_argument(fmt::format("train-predictor: unexpected argument '{}'", extra));
    table.set_assignment(std::string_view(extra).substr(2));
  }
  learner::validate(config);
  maps::MapSet set = read_maps(o.maps);
  spdlog::info("train-predictor config:\n{}", table.describe());
  learner::PredictorTrainOptions options;
  options.config = config;
  options.maps_label = maps_label(o.maps, set);
  options.maps = std::move(set.maps);
  options.run_dir = o.out;
  options.resume_from = o.resume;
  const auto r = learner::train_predictor(options);
  fmt::print("trained {} steps in {:.0f}s; delta_free {} delta_obstacle {}; {}\n", r.steps, r.train_seconds,
             r.delta_free, r.delta_obstacle, r.predictor.string());
  return 0;
}

struct EvalOptions {
  std::string maps;
  std::string checkpoint;
  std::string json;
  std::string levels = "0.25,0.5,0.75";
  double delta_free = -1.0;  // unset: the checkpoint's
  double delta_obstacle = -1.0;
  int threads = 1;
};

// Loads the checkpoint with its δs, or with the ones given (then its own may be missing).
predict::Predictor load_predictor(const std::string& path, double delta_free, double delta_obstacle, int threads) {
  if (path.empty()) throw std::invalid_argument("--checkpoint FILE is required");
  if (delta_free < 0.0 && delta_obstacle < 0.0) return predict::Predictor::load(path, threads);
  auto loaded = models::load_map_predictor(path, threads);
  predict::Thresholds t;
  if (predict::has_thresholds(loaded.metadata)) t = predict::read_thresholds(loaded.metadata, path);
  if (delta_free >= 0.0) t.delta_free = delta_free;
  if (delta_obstacle >= 0.0) t.delta_obstacle = delta_obstacle;
  predict::validate(t, "--delta-free / --delta-obstacle");
  return predict::Predictor(std::move(loaded.model), t);
}

void check_delta_option(double value, const char* name) {
  if (value != -1.0 && !(value >= 0.0 && value <= 1.0)) {
    throw std::invalid_argument(fmt::format("{} {} is not in [0, 1]", name, value));
  }
}

// Two lines per cell set: the scores with an undecided cell counted as a miss, then over the decided cells only.
std::string rows(const char* label, const predict::Scores& s) {
  return fmt::format(
      "{:<11} {:>7.1f}% {:>8.4f} | {:.4f} {:.4f} {:.4f} | {:.4f} {:.4f} {:.4f} | {:.4f}\n"
      "{:<11} {:>8} {:>8} | {:.4f} {:.4f} {:.4f} | {:.4f} {:.4f} {:.4f} | {:.4f}",
      label, 100.0 * s.decided, s.accuracy, s.free.precision, s.free.recall, s.free.f1, s.obstacle.precision,
      s.obstacle.recall, s.obstacle.f1, s.min_f1(), "  decided", "", "", s.free.precision, s.free.recall_decided,
      s.free.f1_decided, s.obstacle.precision, s.obstacle.recall_decided, s.obstacle.f1_decided, s.min_f1_decided());
}

int run_eval(const EvalOptions& o) {
  check_delta_option(o.delta_free, "--delta-free");
  check_delta_option(o.delta_obstacle, "--delta-obstacle");
  if (o.threads < 1 || o.threads > 64)
    throw std::invalid_argument(fmt::format("--threads {} is not in 1..64", o.threads));
  const auto levels = parse_number_list(o.levels, "--levels");
  for (double l : levels) {
    if (!(l > 0.0 && l <= 1.0)) throw std::invalid_argument(fmt::format("--levels: {} is not in (0, 1]", l));
  }
  const maps::MapSet set = read_maps(o.maps);
  predict::Predictor predictor = load_predictor(o.checkpoint, o.delta_free, o.delta_obstacle, o.threads);
  const auto metadata = nn::read_checkpoint_metadata(o.checkpoint);
  if (const auto it = metadata.find("predictor.maps");
      it != metadata.end() &&
      it->second.find(fmt::format("(kind {}, seed {},", set.kind, set.seed)) != std::string::npos) {
    spdlog::warn("{}: the predictor was trained on this map set ({})", o.maps, it->second);
  }
  const predict::Thresholds t = predictor.thresholds();
  const auto by_level = predict::level_samples(set.maps, levels, sim::EnvConfig{}, o.threads);
  fmt::print("{}: {} maps, delta_free {} delta_obstacle {} (free if p <= {:.4f}, obstacle if p >= {:.4f})\n", o.maps,
             set.maps.size(), t.delta_free, t.delta_obstacle, t.free_at_most(), t.obstacle_at_least());
  nlohmann::json out{{"maps", maps_label(o.maps, set)},
                     {"checkpoint", o.checkpoint},
                     {"delta_free", t.delta_free},
                     {"delta_obstacle", t.delta_obstacle},
                     {"levels", nlohmann::json::array()}};
  for (const auto& l : by_level) {
    const auto p = predict::predict_samples(predictor.model(), set.maps, l.samples);
    const auto counts = predict::count_predictions(set.maps, l.samples, p, t);
    const auto syn = predict::score(counts.synthesized);
    const auto unobs = predict::score(counts.unobserved);
    fmt::print("\nexposure {:.0f}% ({} maps reached it; observed {:.1f}% of the building)\n", 100.0 * l.level,
               counts.maps, 100.0 * counts.observed_fraction());
    fmt::print("{:<11} {:>8} {:>8} | {:^20} | {:^20} | {}\n", "cells", "decided", "accuracy", "free P R F1",
               "obstacle P R F1", "min F1");
    fmt::print("{}\n{}\n", rows("synthesized", syn), rows("unobserved", unobs));
    out["levels"].push_back({{"level", l.level},
                             {"maps", counts.maps},
                             {"observed", counts.observed_fraction()},
                             {"synthesized", predict::to_json(syn)},
                             {"unobserved", predict::to_json(unobs)}});
  }
  if (!o.json.empty()) write_file_atomically(o.json, out.dump(2) + "\n");
  return 0;
}

struct TuneOptions {
  std::string maps;
  std::string checkpoint;
  std::string out;
  std::string levels = "0.25,0.5,0.75";
  double target_precision = 0.95;
  int threads = 1;
  // --planning: δs for frontier+pred, by episodes on the maps.
  bool planning = false;
  double target = 0.98;
  double min_map_accuracy = 0.99;
  std::string delta_free_grid = "0.8,0.9,0.93,0.96";
  std::string delta_obstacle_grid = "0.9,0.95,0.98";
  int limit = 0;
  int max_steps = 400;
  std::string json;
};

// --planning: frontier+pred on every (delta_free, delta_obstacle) of the grid; the chosen δs are those with
// the fewest mean steps among the points with 100% success and mean final map accuracy >= the bound.
int run_tune_planning(const TuneOptions& o) {
  if (o.checkpoint.empty()) throw std::invalid_argument("--checkpoint FILE is required");
  if (!o.out.empty())
    throw std::invalid_argument("tune-predictor --planning writes no checkpoint: drop --out (the δs are printed)");
  if (!(o.target > 0.0 && o.target <= 1.0))
    throw std::invalid_argument(fmt::format("--target {} is outside (0, 1]", o.target));
  if (!(o.min_map_accuracy >= 0.0 && o.min_map_accuracy <= 1.0))
    throw std::invalid_argument(fmt::format("--min-map-accuracy {} is outside [0, 1]", o.min_map_accuracy));
  if (o.max_steps < 1) throw std::invalid_argument(fmt::format("--max-steps {} must be >= 1", o.max_steps));
  if (o.threads < 1 || o.threads > 64)
    throw std::invalid_argument(fmt::format("--threads {} is not in 1..64", o.threads));
  const auto free_grid = parse_number_list(o.delta_free_grid, "--delta-free-grid");
  const auto obstacle_grid = parse_number_list(o.delta_obstacle_grid, "--delta-obstacle-grid");
  for (const auto& [grid, name] :
       {std::pair{&free_grid, "--delta-free-grid"}, std::pair{&obstacle_grid, "--delta-obstacle-grid"}}) {
    for (double d : *grid) {
      if (!(d >= 0.0 && d <= 1.0)) throw std::invalid_argument(fmt::format("{}: {} is not in [0, 1]", name, d));
    }
  }
  maps::MapSet set = read_maps(o.maps);
  if (o.limit > 0 && static_cast<std::size_t>(o.limit) < set.maps.size())
    set.maps.resize(static_cast<std::size_t>(o.limit));
  if (set.seed == 1000) {
    spdlog::warn("{}: seed 1000 is the held-out evaluation seed; tune on the tuning maps (seed 100)", o.maps);
  }
  sim::EnvConfig env;
  env.target_exposure = o.target;
  env.max_steps = o.max_steps;
  fmt::print(
      "tune-predictor --planning: frontier+pred on {} maps of {} at target {:g}, bound: 100% success and "
      "mean map accuracy >= {:g}\n",
      set.maps.size(), o.maps, o.target, o.min_map_accuracy);
  fmt::print("{:>10} {:>13} | {:>8} {:>8} {:>9} {:>9} {:>9} {:>8}\n", "delta_free", "delta_obstacle", "success",
             "steps", "map acc", "decided", "observed", "ms/step");
  nlohmann::json table = nlohmann::json::array();
  std::optional<std::size_t> best;
  std::vector<EvalSummary> rows;
  std::vector<std::pair<double, double>> points;
  for (double df : free_grid) {
    for (double dob : obstacle_grid) {
      PlannerOptions p;
      p.name = "frontier+pred";
      p.predictor = o.checkpoint;
      p.delta_free = df;
      p.delta_obstacle = dob;
      EvalRun run;
      run.planner = "frontier+pred";
      run.target = o.target;
      run.max_steps = o.max_steps;
      run.episodes = run_on_maps(make_planner_factory(p), set.maps, env, o.threads, "");
      const EvalSummary s = summarize(run);
      const bool ok = s.success_rate >= 1.0 && s.mean_map_accuracy >= o.min_map_accuracy;
      if (ok && (!best || s.mean_steps < rows[*best].mean_steps)) best = rows.size();
      fmt::print("{:>10g} {:>13g} | {:>7.1f}% {:>8.1f} {:>8.2f}% {:>8.2f}% {:>8.2f}% {:>8.2f}{}\n", df, dob,
                 100 * s.success_rate, s.mean_steps, 100 * s.mean_map_accuracy, 100 * s.mean_map_decided,
                 100 * s.mean_final_observed_exposure, s.mean_decision_ms, ok ? "" : "  (fails the bound)");
      std::fflush(stdout);
      table.push_back({{"delta_free", df},
                       {"delta_obstacle", dob},
                       {"success_rate", s.success_rate},
                       {"mean_steps", s.mean_steps},
                       {"std_steps", s.std_steps},
                       {"mean_map_accuracy", s.mean_map_accuracy},
                       {"mean_map_decided", s.mean_map_decided},
                       {"mean_final_observed_exposure", s.mean_final_observed_exposure},
                       {"mean_decision_ms", s.mean_decision_ms},
                       {"meets_bound", ok}});
      rows.push_back(s);
      points.emplace_back(df, dob);
    }
  }
  nlohmann::json out{{"maps", maps_label(o.maps, set)},
                     {"checkpoint", o.checkpoint},
                     {"target", o.target},
                     {"min_map_accuracy", o.min_map_accuracy},
                     {"table", table},
                     {"met", best.has_value()}};
  if (best) {
    const auto [df, dob] = points[*best];
    fmt::print("chosen: delta_free {:g} delta_obstacle {:g} ({:.1f} steps, map accuracy {:.2f}%, 100% success)\n", df,
               dob, rows[*best].mean_steps, 100 * rows[*best].mean_map_accuracy);
    out["delta_free"] = df;
    out["delta_obstacle"] = dob;
  } else {
    fmt::print("chosen: none: no point of the grid has 100% success and map accuracy >= {:g}\n", o.min_map_accuracy);
  }
  if (!o.json.empty()) write_file_atomically(o.json, out.dump(2) + "\n");
  return 0;
}

int run_tune(const TuneOptions& o) {
  if (o.planning) return run_tune_planning(o);
  if (o.out.empty()) throw std::invalid_argument("tune-predictor: --out FILE is required");
  if (o.checkpoint.empty()) throw std::invalid_argument("--checkpoint FILE is required");
  const auto levels = parse_number_list(o.levels, "--levels");
  const maps::MapSet set = read_maps(o.maps);
  auto loaded = models::load_map_predictor(o.checkpoint, o.threads);
  const auto by_level = predict::level_samples(set.maps, levels, sim::EnvConfig{}, o.threads);
  std::vector<predict::Sample> samples;
  for (const auto& l : by_level) samples.insert(samples.end(), l.samples.begin(), l.samples.end());
  const auto p = predict::predict_samples(*loaded.model, set.maps, samples);
  const auto tuned = predict::tune_thresholds(set.maps, samples, p, {.target_precision = o.target_precision});
  nn::Metadata metadata = loaded.metadata;
  predict::write_thresholds(tuned.thresholds, metadata);
  metadata["predictor.tuning"] = nlohmann::json{
      {"criterion", fmt::format("per class, the smallest delta on the grid whose decisions on "
                                "unobserved building cells have precision >= {}",
                                o.target_precision)},
      {"met", tuned.met},
      {"maps", maps_label(o.maps, set)},
      {"levels", levels},
      {"table", tuned.table}}.dump();
  models::save_model(o.out, *loaded.model, nullptr, metadata);
  fmt::print("delta_free {} delta_obstacle {}{}; wrote {} (weights only)\n", tuned.thresholds.delta_free,
             tuned.thresholds.delta_obstacle,
             tuned.met ? "" : " (target precision not reached: the most precise deltas)", o.out);
  return 0;
}

}  // namespace

void add_predictor_commands(CLI::App& app, CommandTable& table) {
  auto t = std::make_shared<TrainOptions>();
  CLI::App* train = app.add_subcommand("train-predictor", "train the map predictor and tune its thresholds");
  train->add_option("--maps", t->maps, "training map-set file (its last validation_fraction are validation maps)");
  train->add_option("--out", t->out, "run folder: metrics.jsonl, checkpoints/, predictor.safetensors");
  train->add_option("--config", t->config_file, "YAML file of predictor training config fields");
  train->add_option("--resume", t->resume, "continue from this checkpoint (RUN_DIR/checkpoints/latest.safetensors)");
  train->add_flag("--help-config", t->help_config, "list every config field with its default");
  train->allow_extras();
  table.add(train, [t, train] { return run_train(*train, *t); });

  auto e = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand("eval-predictor", "score the thresholded predictor at several exposure levels");
  eval->add_option("--maps", e->maps, "map-set file (held-out maps)");
  eval->add_option("--checkpoint", e->checkpoint, "map predictor checkpoint (with tuned deltas)");
  eval->add_option("--json", e->json, "write the results as JSON");
  eval->add_option("--levels", e->levels, "exposure levels of the frontier planner's observations")
      ->capture_default_str();
  eval->add_option("--delta-free", e->delta_free, "override the checkpoint's delta_free");
  eval->add_option("--delta-obstacle", e->delta_obstacle, "override the checkpoint's delta_obstacle");
  eval->add_option("--threads", e->threads, "threads")->capture_default_str();
  table.add(eval, [e] { return run_eval(*e); });

  auto u = std::make_shared<TuneOptions>();
  CLI::App* tune =
      app.add_subcommand("tune-predictor", "tune a predictor's deltas on a map set and write a copy with them");
  tune->add_option("--maps", u->maps, "tuning map-set file (never the evaluation maps)");
  tune->add_option("--checkpoint", u->checkpoint, "map predictor checkpoint");
  tune->add_option("--out", u->out, "the tuned copy (weights and deltas, no optimiser state)");
  tune->add_option("--levels", u->levels, "exposure levels of the tuning observations")->capture_default_str();
  tune->add_option("--target-precision", u->target_precision, "required precision of each class on unobserved cells")
      ->capture_default_str();
  tune->add_option("--threads", u->threads, "threads")->capture_default_str();
  tune->add_flag("--planning", u->planning,
                 "tune the deltas for frontier+pred instead: the fewest steps at --target with 100% success and mean "
                 "final map accuracy >= --min-map-accuracy (prints the table; writes no checkpoint)");
  tune->add_option("--target", u->target, "--planning: target exposure (with prediction)")->capture_default_str();
  tune->add_option("--min-map-accuracy", u->min_map_accuracy, "--planning: bound on the mean final map accuracy")
      ->capture_default_str();
  tune->add_option("--delta-free-grid", u->delta_free_grid, "--planning: delta_free values")->capture_default_str();
  tune->add_option("--delta-obstacle-grid", u->delta_obstacle_grid, "--planning: delta_obstacle values")
      ->capture_default_str();
  tune->add_option("--limit", u->limit, "--planning: use only the first N maps (0 = all)")->capture_default_str();
  tune->add_option("--max-steps", u->max_steps, "--planning: step limit of an episode")->capture_default_str();
  tune->add_option("--json", u->json, "--planning: write the table and the choice as JSON");
  table.add(tune, [u] { return run_tune(*u); });
}

}  // namespace surveyor::tools
