#pragma once
// Builds planners by their stable names (frontier, nearest; later ppo, frontier+pred, ppo+pred).
#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "common/planning/frontier_planner.hpp"
#include "common/planning/planner.hpp"

namespace surveyor::tools {

struct PlannerOptions {
  std::string name = "frontier";                // planner name
  planning::FrontierConfig frontier;            // cost-utility settings (defaults: the tuned values)
  std::string form = "exp";                     // cost-utility form: linear | exp
};

// Declares --planner, --lambda, --form on `cmd`.
void add_planner_options(CLI::App& cmd, PlannerOptions& options);

// A function that makes one fresh planner per call (each worker thread owns its own).
// Throws std::invalid_argument for an unknown planner name or form.
[[nodiscard]] std::function<std::unique_ptr<planning::Planner>()> make_planner_factory(const PlannerOptions& options);

}  // namespace surveyor::tools
