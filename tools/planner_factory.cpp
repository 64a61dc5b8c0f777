#include "tools/planner_factory.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "common/dds/run_scope.hpp"
#include "common/predict/predicted_planner.hpp"
#include "common/predict/predictor.hpp"
#include "common/predict/prior_gain_planner.hpp"
#include "learner/checkpoint.hpp"
#include "learner/policy_planner.hpp"
#include "predictor_service/service_source.hpp"

namespace surveyor::tools {
namespace {
// How long a frontier+pred planner whose service did not answer plans without asking it again.
constexpr std::chrono::milliseconds kServiceRetry{1000};
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

std::string predictor_run(const PlannerOptions& options) {
  return options.predictor_run.empty() ? std::string("default") : options.predictor_run;
}

double FrontierKnob::get(const planning::FrontierConfig& c) const {
  return std::visit([&](auto f) { return static_cast<double>(c.*f); }, field);
}

void FrontierKnob::set(planning::FrontierConfig& c, double value) const {
  std::visit(
      [&](auto f) {
        using T = std::remove_reference_t<decltype(c.*f)>;
        c.*f = std::is_integral_v<T> ? static_cast<T>(std::lround(value)) : static_cast<T>(value);
      },
      field);
}

const std::vector<FrontierKnob>& frontier_knobs() {
  using C = planning::FrontierConfig;
  static const std::vector<FrontierKnob> knobs{
      {"tour-cluster-size", "tour-cluster-sizes", "tour_cluster_size",
       "head for the first frontier cluster of a global tour, clusters of at most N cells (0 = off)",
       &C::tour_cluster_size, 0},
      {"tour-min-gain", "tour-min-gains", "tour_min_gain",
       "tour: clusters exposing fewer cells than this are visited last", &C::tour_min_gain, 1, kInf,
       [](const C& c) { return c.tour_cluster_size > 0; }},
      {"pocket-bonus", "pocket-bonuses", "pocket_bonus",
       "extra weight of a pocket cell (all its viewpoints within --pocket-radius steps; 0 = off)", &C::pocket_bonus, 0},
      {"return-weight", "return-weights", "return_weight",
       "lookahead goals pay this times the walk back to the pocket cells they leave (0 = off)", &C::return_weight, 0},
      {"pocket-radius", "pocket-radii", "pocket_radius", "pocket: steps from the agent", &C::pocket_radius, 0, kInf,
       [](const C& c) { return c.pocket_bonus > 0 || c.return_weight > 0; }},
      {"end-lambda", "end-lambdas", "end_lambda", "lambda once the known exposure reaches --end-exposure (< 0 = off)",
       &C::end_lambda},
      {"end-exposure", "end-exposures", "end_exposure", "known exposure where --end-lambda starts", &C::end_exposure, 0,
       1, [](const C& c) { return c.end_lambda >= 0.0; }},
      {"lookahead-top-k", "lookahead-top-ks", "lookahead_top_k",
       "re-rank the K best goals by the best second goal after each (0 = off)", &C::lookahead_top_k, 0},
      {"lookahead-weight", "lookahead-weights", "lookahead_weight", "lookahead: weight of the second goal",
       &C::lookahead_weight, 0, kInf, [](const C& c) { return c.lookahead_top_k > 0; }},
      {"finish-target", "finish-targets", "finish_target",
       "the episode's target exposure: the nearest goal whose path would reach it wins (0 = off)", &C::finish_target, 0,
       1},
      {"switch-margin", "switch-margins", "switch_margin",
       "keep the previous goal unless the best beats its score by this fraction (0 = off)", &C::switch_margin, 0},
      {"tour-weight", "tour-weights", "tour_weight",
       "path-gain goals lose exp(-this * the extra steps of the tour over the frontier they leave; 0 = off)",
       &C::tour_weight, 0},
      {"tour-weight-cluster-size", "tour-weight-cluster-sizes", "tour_weight_cluster_size",
       "tour weight: frontier clusters of at most N cells", &C::tour_weight_cluster_size, 1, kInf,
       [](const C& c) { return c.tour_weight > 0; }},
      {"tour-weight-min-cells", "tour-weight-min-cells", "tour_weight_min_cells",
       "tour weight: clusters with fewer unknown cells are not stops", &C::tour_weight_min_cells, 1, kInf,
       [](const C& c) { return c.tour_weight > 0; }},
      {"room-factor", "room-factors", "room_factor",
       "keep the goals in a started room while its best scores this fraction of the best (0 = off)", &C::room_factor,
       0},
      {"room-radius", "room-radii", "room_radius", "rooms: steps within which a room counts as started",
       &C::room_radius, 0, kInf, [](const C& c) { return c.room_factor > 0; }},
      {"room-min-gain", "room-min-gains", "room_min_gain", "rooms: cells a started room's best must expose",
       &C::room_min_gain, 0, kInf, [](const C& c) { return c.room_factor > 0; }},
      {"room-max-doors", "room-max-doors", "room_max_doors", "rooms: known doors above which a region is a hub",
       &C::room_max_doors, 1, kInf, [](const C& c) { return c.room_factor > 0; }},
  };
  return knobs;
}

void add_planner_options(CLI::App& cmd, PlannerOptions& options) {
  cmd.add_option(
         "--planner", options.name,
         "planner: frontier (cost-utility), nearest, ppo (needs --checkpoint), frontier+pred (needs --predictor "
         "or --predictor-service), frontier+prior (the frontier planner on the observed map whose rays stop at "
         "predicted obstacles: needs --predictor or --predictor-service), ppo+pred (needs --checkpoint; its "
         "predictor and δs unless given, and judged on the observed map if trained with predictor_use prior)")
      ->capture_default_str();
  cmd.add_option("--predictor", options.predictor,
                 "+pred planners: map predictor checkpoint (.safetensors with its tuned deltas)");
  cmd.add_flag("--predictor-service", options.predictor_service,
               "+pred planners: ask a running surveyor-predictor (in --run) instead of a local copy; needs "
               "--delta-free and --delta-obstacle (the checkpoint's δs: the replies carry none)");
  cmd.add_option("--predictor-timeout-ms", options.predictor_timeout_ms,
                 "--predictor-service: wait this long for a reply, then plan the step without prediction")
      ->capture_default_str();
  cmd.add_option("--run", options.predictor_run,
                 "--predictor-service: the run (DDS partition) the surveyor-predictor serves (default: default)");
  cmd.add_option("--predict-every-cells", options.predict_every_cells,
                 "+pred planners: re-run the predictor once this many cells were newly observed (1 = on every change)")
      ->capture_default_str();
  cmd.add_option("--checkpoint", options.checkpoint,
                 "ppo: policy checkpoint (.safetensors); it carries its own settings");
  cmd.add_flag("--sample", options.sample, "ppo: sample moves from the policy instead of taking the most probable");
  cmd.add_option("--seed", options.seed, "ppo: sampling seed")->capture_default_str();
  cmd.add_option("--fallback-after", options.fallback_after,
                 "ppo: hand over to the frontier planner after this many moves without a new cell (0 = never)")
      ->capture_default_str();
  cmd.add_option("--delta-free", options.delta_free,
                 "+pred planners: use this delta_free instead of the checkpoint's (in [0, 1])");
  cmd.add_option("--delta-obstacle", options.delta_obstacle,
                 "+pred planners: use this delta_obstacle instead of the checkpoint's (in [0, 1])");
  cmd.add_option("--lambda", options.frontier.lambda, "cost weight of the cost-utility frontier planner")
      ->capture_default_str();
  cmd.add_option("--form", options.form,
                 "cost-utility form: linear (u - lambda*d), exp (u * exp(-lambda*d)), rate (u / (d + lambda))")
      ->capture_default_str();
  cmd.add_option("--path-gain-top-k", options.frontier.path_gain_top_k,
                 "re-rank the K best goals by the gain along their path")
      ->capture_default_str();
  for (const FrontierKnob& k : frontier_knobs()) {
    std::visit(
        [&](auto field) { cmd.add_option("--" + k.option, options.frontier.*field, k.help)->capture_default_str(); },
        k.field);
  }
  cmd.add_flag("--commit", options.frontier.commit, "keep a goal until reached or worthless");
  cmd.add_option("--all-cells", options.frontier.all_cells,
                 "score every reachable known free cell, not only frontier cells")
      ->capture_default_str();
}

namespace {
// The PPO policy of --checkpoint as a planner, one per call (a policy is not thread-safe).
std::function<std::unique_ptr<planning::Planner>()> policy_factory(const PlannerOptions& options,
                                                                   const planning::FrontierConfig& fallback) {
  const learner::PolicyPlannerOptions ppo{options.sample, options.seed, options.fallback_after, fallback};
  (void)learner::load_policy_checkpoint(options.checkpoint, 1);  // fail now, naming the file, if it is bad
  const std::string path = options.checkpoint;
  return [ppo, path]() -> std::unique_ptr<planning::Planner> {
    return std::make_unique<learner::PolicyPlanner>(learner::load_policy_checkpoint(path, 1).policy, ppo);
  };
}
}  // namespace

std::function<std::unique_ptr<planning::Planner>()> make_planner_factory(const PlannerOptions& options,
                                                                         std::shared_ptr<predict::PredictionUse> use) {
  planning::FrontierConfig config = options.frontier;
  if (options.form == "linear") {
    config.form = planning::CostUtilityForm::kLinear;
  } else if (options.form == "exp") {
    config.form = planning::CostUtilityForm::kExp;
  } else if (options.form == "rate") {
    config.form = planning::CostUtilityForm::kRate;
  } else {
    throw std::invalid_argument(fmt::format("--form '{}' is not one of: linear, exp, rate", options.form));
  }
  if (!(config.lambda >= 0.0)) throw std::invalid_argument(fmt::format("--lambda {} must be >= 0", config.lambda));
  const bool ppo = options.name == "ppo" || options.name == "ppo+pred";
  const bool prior = options.name == "frontier+prior";
  const bool pred = options.name == "frontier+pred" || options.name == "ppo+pred" || prior;
  if (!ppo && (!options.checkpoint.empty() || options.sample || options.fallback_after != 0)) {
    throw std::invalid_argument(fmt::format(
        "--checkpoint, --sample and --fallback-after apply to --planner ppo and ppo+pred, not '{}'", options.name));
  }
  if (!pred && (!options.predictor.empty() || options.predictor_service || options.predict_every_cells != 1 ||
                options.delta_free != -1.0 || options.delta_obstacle != -1.0)) {
    throw std::invalid_argument(
        fmt::format("--predictor, --predictor-service, --predict-every-cells, --delta-free and --delta-obstacle "
                    "apply to --planner frontier+pred, frontier+prior and ppo+pred, not '{}'",
                    options.name));
  }
  if (ppo) {
    if (options.checkpoint.empty())
      throw std::invalid_argument(fmt::format("--planner {} needs --checkpoint FILE", options.name));
    if (options.fallback_after < 0)
      throw std::invalid_argument(fmt::format("--fallback-after {} must be >= 0", options.fallback_after));
  }
  if (!options.predictor_service && (options.predictor_timeout_ms != 1000 || !options.predictor_run.empty())) {
    throw std::invalid_argument("--predictor-timeout-ms and --run apply to --predictor-service");
  }
  if (options.name == "frontier") {
    config.mode = planning::FrontierMode::kCostUtility;
  } else if (options.name == "nearest") {
    config.mode = planning::FrontierMode::kNearest;
  } else if (options.name == "ppo") {
    // Without the predictor it was trained with, such a policy would plan on inputs it never saw.
    const learner::PpoConfig trained = learner::load_policy_checkpoint(options.checkpoint, 1).info.config;
    if (!trained.predictor.empty()) {
      throw std::invalid_argument(fmt::format(
          "--checkpoint {} was trained with the map predictor {} (predictor_use: {}): evaluate it with --planner "
          "ppo+pred, which reads the predictor and its δs from the checkpoint",
          options.checkpoint, trained.predictor, trained.predictor_use));
    }
    config.mode = planning::FrontierMode::kCostUtility;
    return policy_factory(options, config);
  } else if (pred) {
    if (!options.predictor.empty() && options.predictor_service) {
      throw std::invalid_argument(
          "--predictor and --predictor-service exclude each other: a local copy of the network, or the service");
    }
    config.mode = planning::FrontierMode::kCostUtility;
    // ppo+pred: the policy is the planner on the synthesised map, and its checkpoint says which predictor,
    // δs and predictor cadence it was trained with (each flag given overrides it).
    std::function<std::unique_ptr<planning::Planner>()> inner;
    std::string predictor = options.predictor;
    int predict_every_cells = options.predict_every_cells;
    double delta_free = options.delta_free;
    double delta_obstacle = options.delta_obstacle;
    bool as_prior = prior;
    if (options.name == "ppo+pred") {
      inner = policy_factory(options, config);
      const learner::PpoConfig trained = learner::load_policy_checkpoint(options.checkpoint, 1).info.config;
      if (predictor.empty() && !options.predictor_service) predictor = trained.predictor;
      if (predict_every_cells == 1) predict_every_cells = trained.predict_every_cells;
      if (delta_free == -1.0) delta_free = trained.predictor_delta_free;
      if (delta_obstacle == -1.0) delta_obstacle = trained.predictor_delta_obstacle;
      as_prior = trained.predictor_use == "prior";  // judged as it was trained: on the observed map
    }
    if (predictor.empty() && !options.predictor_service)
      throw std::invalid_argument(fmt::format(
          "--planner {} needs --predictor CHECKPOINT (a map predictor .safetensors) or --predictor-service{}",
          options.name, options.name == "ppo+pred" ? " (the policy checkpoint names no predictor)" : ""));
    if (predict_every_cells < 1) {
      throw std::invalid_argument(fmt::format("--predict-every-cells {} must be >= 1", predict_every_cells));
    }
    // -1 (the default) keeps the checkpoint's value; anything else must be a δ.
    for (const auto& [value, flag] :
         {std::pair{delta_free, "--delta-free"}, std::pair{delta_obstacle, "--delta-obstacle"}}) {
      if (value != -1.0 && !(value >= 0.0 && value <= 1.0))
        throw std::invalid_argument(fmt::format("{} {} is outside [0, 1]", flag, value));
    }
    const predict::PredictedPlannerConfig pc{config, predict_every_cells};
    // The planner over a source of probabilities: frontier+prior (and a policy trained with predictor_use
    // prior) reads them for its gain estimates only, the others plan on the synthesised map.
    const auto planner_on = [as_prior, pc](
                                std::shared_ptr<predict::ProbabilitySource> source, const predict::Thresholds& t,
                                const std::string& label, const std::shared_ptr<predict::PredictionUse>& counts,
                                std::unique_ptr<planning::Planner> policy) -> std::unique_ptr<planning::Planner> {
      if (as_prior) {
        return std::make_unique<predict::PriorGainPlanner>(std::move(source), t, pc.frontier, pc.predict_every_cells,
                                                           label, counts, std::move(policy));
      }
      return std::make_unique<predict::PredictedPlanner>(std::move(source), t, pc, label, counts, std::move(policy));
    };
    if (options.predictor_service) {
      if (delta_free < 0.0 || delta_obstacle < 0.0) {
        throw std::invalid_argument(
            "--predictor-service needs --delta-free and --delta-obstacle: the service's replies carry the model "
            "version but not its δs (give the served checkpoint's: predictor.delta_free / predictor.delta_obstacle "
            "in its metadata, printed by `surveyor eval-predictor`)");
      }
      if (options.predictor_timeout_ms < 1) {
        throw std::invalid_argument(
            fmt::format("--predictor-timeout-ms {} must be >= 1", options.predictor_timeout_ms));
      }
      const predict::Thresholds t{delta_free, delta_obstacle};
      const predictor_service::ClientOptions client{.run = predictor_run(options),
                                                    .timeout = std::chrono::milliseconds(options.predictor_timeout_ms)};
      dds::check_run_name(client.run);  // fail now, naming the run
      const std::string label = fmt::format(
          "surveyor-predictor of run '{}' (delta_free={:g}, delta_obstacle={:g}, "
          "timeout {} ms)",
          client.run, t.delta_free, t.delta_obstacle, options.predictor_timeout_ms);
      if (!use) use = std::make_shared<predict::PredictionUse>();
      return [planner_on, client, label, t, use, inner]() -> std::unique_ptr<planning::Planner> {
        return planner_on(std::make_shared<predictor_service::ServiceProbabilitySource>(client, kServiceRetry, use), t,
                          label, use, inner ? inner() : nullptr);
      };
    }
    const predict::Thresholds t = learner::prediction_thresholds(predict::Predictor::load(predictor, 1).thresholds(),
                                                                 delta_free, delta_obstacle);  // fail now if bad
    const bool override_deltas = delta_free >= 0.0 || delta_obstacle >= 0.0;
    const std::string path = predictor;
    const std::string label =
        fmt::format("{} (delta_free={:g}, delta_obstacle={:g}{})", std::filesystem::path(path).filename().string(),
                    t.delta_free, t.delta_obstacle, override_deltas ? ", overriding the predictor checkpoint's" : "");
    return [planner_on, path, label, t, use, inner]() -> std::unique_ptr<planning::Planner> {
      return planner_on(std::make_shared<predict::LocalProbabilitySource>(
                            std::make_shared<predict::Predictor>(predict::Predictor::load(path, 1))),
                        t, label, use, inner ? inner() : nullptr);
    };
  } else {
    throw std::invalid_argument(fmt::format(
        "--planner '{}' is not one of: frontier, nearest, ppo, frontier+pred, frontier+prior, ppo+pred", options.name));
  }
  return
      [config]() -> std::unique_ptr<planning::Planner> { return std::make_unique<planning::FrontierPlanner>(config); };
}

}  // namespace surveyor::tools
