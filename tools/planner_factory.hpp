#pragma once
// Builds planners by their stable names: frontier (cost-utility), nearest, ppo (a trained policy from
// --checkpoint, optionally with the frontier fallback), frontier+pred (the cost-utility planner on the map
// predictor's synthesised map, --predictor CHECKPOINT for a local copy of the network or --predictor-service
// for a surveyor-predictor over DDS), frontier+prior (the cost-utility planner on the observed map, its rays
// stopped by the predicted obstacles of the same predictor sources), ppo+pred (a PPO policy trained with prediction in
// the loop, on the same synthesised map: --checkpoint; its predictor, δs and cadence unless given).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/planning/frontier_planner.hpp"
#include "common/planning/planner.hpp"
#include "common/predict/probability_source.hpp"

namespace surveyor::tools {

struct PlannerOptions {
  std::string name = "frontier";      // planner name
  planning::FrontierConfig frontier;  // cost-utility settings (defaults: the tuned values)
  std::string form = "exp";           // cost-utility form: linear | exp
  std::string checkpoint;             // ppo: the policy checkpoint
  bool sample = false;                // ppo: sample instead of greedy
  std::uint64_t seed = 1;             // ppo: sampling seed
  int fallback_after = 0;             // ppo: frontier fallback after this many moves without a new cell
  std::string predictor;              // +pred: the map predictor checkpoint (δs in its metadata)
  int predict_every_cells = 1;        // +pred: re-run the predictor after this many newly observed cells
  double delta_free = -1.0;           // +pred: override the checkpoint's δs (-1: keep the checkpoint's)
  double delta_obstacle = -1.0;
  bool predictor_service = false;   // +pred: probabilities from surveyor-predictor (needs both δs given)
  int predictor_timeout_ms = 1000;  // --predictor-service: wait this long for a reply, then plan without
  std::string predictor_run;        // --predictor-service: the service's run (DDS partition); empty: "default"
};

// One refinement of the cost-utility planner that both `eval` (one value, --<option>) and `tune-frontier` (a
// list to cross, --<plural>) take: one table holds the flag names, the field, the range tune-frontier accepts,
// the JSON key and when a value matters, so the two commands cannot drift apart.
struct FrontierKnob {
  std::string option;  // "tour-cluster-size"
  std::string plural;  // "tour-cluster-sizes"
  std::string key;     // JSON and printed trials: "tour_cluster_size"
  std::string help;
  std::variant<int planning::FrontierConfig::*, double planning::FrontierConfig::*> field;
  double min = -std::numeric_limits<double>::infinity();  // tune-frontier refuses values outside [min, max]
  double max = std::numeric_limits<double>::infinity();
  // Null: always; else tune-frontier tries the values past the list's first only where this holds (a tour's
  // min gain without a tour means nothing).
  bool (*matters)(const planning::FrontierConfig&) = nullptr;

  [[nodiscard]] bool is_int() const { return std::holds_alternative<int planning::FrontierConfig::*>(field); }
  [[nodiscard]] double get(const planning::FrontierConfig& c) const;
  void set(planning::FrontierConfig& c, double value) const;  // int fields take the value rounded
};

// Every knob, in the order tune-frontier crosses them.
[[nodiscard]] const std::vector<FrontierKnob>& frontier_knobs();

// The run the service of --predictor-service is asked in.
[[nodiscard]] std::string predictor_run(const PlannerOptions& options);

// Declares --planner, --lambda, --form, --checkpoint, --sample, --seed, --fallback-after, --predictor,
// --predict-every-cells, --delta-free, --delta-obstacle, --predictor-service, --predictor-timeout-ms, --run (and
// the cost-utility refinements) on `cmd`.
void add_planner_options(CLI::App& cmd, PlannerOptions& options);

// A function that makes one fresh planner per call (each worker thread owns its own).
// Throws std::invalid_argument for an unknown planner name or form, and std::runtime_error for a
// checkpoint that cannot be loaded (loaded once here, so a bad file fails before any episode runs).
// frontier+pred planners add their moves, and with --predictor-service their requests, to `use` (if given).
[[nodiscard]] std::function<std::unique_ptr<planning::Planner>()> make_planner_factory(
    const PlannerOptions& options, std::shared_ptr<predict::PredictionUse> use = {});

}  // namespace surveyor::tools
