#pragma once
// Builds planners by their stable names: frontier (cost-utility), nearest, ppo (a trained policy from
// --checkpoint, optionally with the frontier fallback), frontier+pred (the cost-utility planner on the map
// predictor's synthesised map, --predictor CHECKPOINT for a local copy of the network or --predictor-service
// for a surveyor-predictor over DDS); later ppo+pred.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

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
