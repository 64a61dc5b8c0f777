#pragma once
// Runs one planner on one map until the episode ends, recording what the evaluation reports.
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/planning/planner.hpp"
#include "common/sim/mapping_env.hpp"

namespace surveyor::planning {

struct EpisodeRecord {
  std::string map_id;
  int steps = 0;         // steps taken (collisions included)
  bool success = false;  // target exposure reached within max_steps
  bool gave_up = false;  // the planner had nothing left to explore before the end
  int collisions = 0;
  int fallback_moves = 0;  // moves the planner's fallback decided (Planner::fallback_moves)
  double final_exposure = 0.0;
  std::vector<float> exposure_curve;          // exposure after reset and after every step: [steps + 1]
  std::vector<Cell> path;                     // agent cells, start first: [steps + 1]
  double decision_seconds = 0.0;              // total wall time spent inside the planner
  std::vector<std::uint8_t> final_knowledge;  // the knowledge map at the end: [height * width]
};

EpisodeRecord run_episode(Planner& planner, const Map& map, const sim::EnvConfig& config);

}  // namespace surveyor::planning
