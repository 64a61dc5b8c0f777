#include "tools/planner_factory.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::tools {

void add_planner_options(CLI::App& cmd, PlannerOptions& options) {
  cmd.add_option("--planner", options.name, "planner: frontier (cost-utility), nearest")->capture_default_str();
  cmd.add_option("--lambda", options.frontier.lambda, "cost weight of the cost-utility frontier planner")
      ->capture_default_str();
  cmd.add_option("--form", options.form, "cost-utility form: linear (u - lambda*d), exp (u * exp(-lambda*d)), rate (u / (d + lambda))")
      ->capture_default_str();
  cmd.add_option("--path-gain-top-k", options.frontier.path_gain_top_k, "re-rank the K best goals by the gain along their path")
      ->capture_default_str();
  cmd.add_flag("--commit", options.frontier.commit, "keep a goal until reached or worthless");
  cmd.add_option("--all-cells", options.frontier.all_cells, "score every reachable known free cell, not only frontier cells")
      ->capture_default_str();
}

std::function<std::unique_ptr<planning::Planner>()> make_planner_factory(const PlannerOptions& options) {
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
  if (options.name == "frontier") {
    config.mode = planning::FrontierMode::kCostUtility;
  } else if (options.name == "nearest") {
    config.mode = planning::FrontierMode::kNearest;
  } else {
    throw std::invalid_argument(fmt::format("--planner '{}' is not one of: frontier, nearest", options.name));
  }
  return [config] { return std::make_unique<planning::FrontierPlanner>(config); };
}

}  // namespace surveyor::tools
