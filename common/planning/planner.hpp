#pragma once
// A motion planner chooses the agent's next move from what the agent knows: the knowledge map (observed
// cells, or observed + predicted cells for the "+pred" planners), its cell, and its sensor. It never sees
// the true map.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/sim/knowledge.hpp"
#include "common/sim/sensor.hpp"

namespace surveyor::planning {

struct PlannerInput {
  const sim::KnowledgeMap& knowledge;
  Cell agent;
  const sim::RayTable& rays;
  // Optional layout prior for gain estimates: [height * width], nonzero for an unknown cell that rays stop at
  // (a predicted obstacle), as they stop at a known one. Only what a move is expected to reveal reads it;
  // paths, frontiers and the exposure never do. Empty: unknown cells are open to the rays.
  std::span<const std::uint8_t> view_blockers = {};
};

class Planner {
 public:
  Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;
  virtual ~Planner() = default;

  [[nodiscard]] virtual std::string name() const = 0;
  // Called at the start of every episode.
  virtual void reset() {}
  // Called before reset() by a caller that runs several episodes on one instance (tools::run_on_maps): a
  // planner that draws random numbers restarts its draws from `episode`, so what it does on an episode does
  // not depend on which episodes the instance ran before, and an evaluation on many threads equals one on one.
  virtual void seed_episode(std::uint64_t /*episode*/) {}
  // The next action (0..7), or nullopt when the planner has nothing left to explore (no reachable
  // frontier): the episode cannot make progress and the caller should end it.
  virtual std::optional<int> act(const PlannerInput& input) = 0;
  // Moves another planner decided on this one's behalf since construction (the PPO policy's frontier
  // fallback), so an evaluation shows how much of a result leans on the baseline.
  [[nodiscard]] virtual std::int64_t fallback_moves() const { return 0; }
  // Per action, the decisions this planner made since construction, for a planner that decides among a fixed
  // set of options (a goal-action policy: which goal or planner it chose); empty for every other planner.
  [[nodiscard]] virtual std::vector<std::int64_t> decisions() const { return {}; }
};

}  // namespace surveyor::planning
