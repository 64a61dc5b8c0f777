#pragma once
// Runs a planner over a list of maps on several threads, one planner instance per thread, and returns
// the episodes in map order. Each episode's planner is seeded with its map's index (Planner::seed_episode),
// so the results, sampled ones included, do not depend on the thread count.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/planning/episode.hpp"
#include "common/sim/mapping_env.hpp"

namespace surveyor::tools {

using PlannerFactory = std::function<std::unique_ptr<planning::Planner>()>;

// `label` names the work in the progress lines, printed to stderr every few seconds; empty = silent.
[[nodiscard]] std::vector<planning::EpisodeRecord> run_on_maps(const PlannerFactory& factory,
                                                               const std::vector<Map>& maps,
                                                               const sim::EnvConfig& config, int threads,
                                                               const std::string& label);

}  // namespace surveyor::tools
