#pragma once
// Frontier-based exploration, the paper's baseline.
//
// A frontier cell is a known free cell with an unknown 4-neighbour (grid_search.hpp). Each step the
// planner recomputes shortest paths on the known map and picks a goal among the reachable frontier cells:
//  - kNearest (Yamauchi 1997): the closest frontier cell;
//  - kCostUtility: the cell maximising a cost-utility score of
//        utility = unknown cells its 16 rays would cross, casting into the known map with unknown cells
//                  treated as open (stopping at known obstacles), each cell counted once;
//        cost    = shortest-path steps from the agent over known free cells;
//    in one of two forms: kLinear  score = utility - lambda * cost
//                         kExp     score = utility * exp(-lambda * cost)
//                         kRate    score = utility / (cost + lambda)   (cells gained per step).
// Two refinements, both on by default because they measured better on the tuning maps (docs/RESULTS.md):
// `all_cells` scores every reachable known free cell, not only frontier cells (a cell one step back from
// the frontier often sees more), and `path_gain_top_k` re-ranks the best goals by the unknown cells the
// rays would cross from every cell of the path to them, so a goal whose path itself explores wins.
// It then takes the first step of a shortest path. Paths run over known free cells only and obey the
// move rule, so the planner never collides; replanning every step means it reacts to every new cell.
// Ties go to the previous goal, then to the nearer cell, then to the lower cell index, so there is no
// dithering between equal goals. The planner gives up (nullopt) only when no frontier is reachable.
//
// lambda and the form are tuned on training maps (tools: `surveyor tune-frontier`), see docs/RESULTS.md.
#include <optional>
#include <string>
#include <vector>

#include "common/planning/grid_search.hpp"
#include "common/planning/planner.hpp"

namespace surveyor::planning {

enum class FrontierMode { kNearest, kCostUtility };
enum class CostUtilityForm { kLinear, kExp, kRate };

struct FrontierConfig {
  FrontierMode mode = FrontierMode::kCostUtility;
  CostUtilityForm form = CostUtilityForm::kExp;
  double lambda = 0.3;       // cost weight, tuned on the d1 tuning split (docs/RESULTS.md)
  bool commit = false;       // keep the goal until reached or worthless instead of re-choosing every step
  bool all_cells = true;     // candidates: every reachable known free cell (next-best-view), not just frontiers
  int path_gain_top_k = 32;  // re-rank this many best goals by the cells their whole path would expose
};

class FrontierPlanner final : public Planner {
 public:
  explicit FrontierPlanner(const FrontierConfig& config) : config_(config) {}

  [[nodiscard]] std::string name() const override;
  void reset() override { previous_goal_ = -1; }
  std::optional<int> act(const PlannerInput& input) override;

  // Utility of standing at cell i (exposed for tests and tools).
  [[nodiscard]] int utility(const PlannerInput& input, int i);
  // The goal chosen by the last act() call, -1 if none.
  [[nodiscard]] int last_goal() const { return previous_goal_; }

 private:
  [[nodiscard]] double score(int utility, int cost) const;
  void begin_count(const sim::KnowledgeMap& k);      // starts a fresh "each cell once" count
  int count_from(const PlannerInput& input, int i);  // adds the unknown cells rays from i would cross
  int path_utility(const PlannerInput& input, int goal);

  struct Candidate {
    double score;
    int cell;
  };

  FrontierConfig config_;
  DistanceField field_;
  std::vector<std::uint32_t> stamp_;  // per-cell mark so each utility counts a cell once
  std::uint32_t stamp_value_ = 0;
  std::vector<Candidate> candidates_;
  std::vector<int> path_;
  int previous_goal_ = -1;
};

}  // namespace surveyor::planning
