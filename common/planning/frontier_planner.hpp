#pragma once
// Frontier-based exploration, the paper's baseline.
//
// A frontier cell is a known free cell with an unknown 4-neighbour (grid_search.hpp). Each step the
// planner recomputes shortest paths on the known map and picks a goal among the reachable frontier cells:
//  - kNearest (Yamauchi 1997): the closest frontier cell;
//  - kCostUtility: the cell maximising a cost-utility score of
//        utility = unknown cells its 16 rays would cross, casting into the known map with unknown cells
//                  treated as open (stopping at known obstacles, and at the view blockers when the input
//                  has them: a predicted wall, frontier+prior), each cell counted once;
//        cost    = shortest-path steps from the agent over known free cells;
//    in one of two forms: kLinear  score = utility - lambda * cost
//                         kExp     score = utility * exp(-lambda * cost)
//                         kRate    score = utility / (cost + lambda)   (cells gained per step).
// Two refinements, both on by default because they measured better on the tuning maps (docs/RESULTS.md):
// `all_cells` scores every reachable known free cell, not only frontier cells (a cell one step back from
// the frontier often sees more), and `path_gain_top_k` re-ranks the best goals by the unknown cells the
// rays would cross from every cell of the path to them, so a goal whose path itself explores wins.
// `tour_cluster_size` > 0 adds a global tour over the frontier (the FUEL / TARE idea), against the greedy
// rule's habit of leaving small pockets behind and walking back for them at the end:
//  - the reachable frontier cells are grouped into clusters of at most tour_cluster_size 8-connected cells
//    (grown in order of distance from the agent), and every unknown cell is given to the cluster it is
//    nearest to through unknown cells (4-connected flood from the frontier);
//  - a cluster's gain is the most of its unknown cells one reachable cell's rays would cross; clusters
//    with a gain under tour_min_gain stay out of the tour while any other cluster is left;
//  - the clusters are ordered by a short open tour from the agent (nearest neighbour, then 2-opt), with
//    the shortest-path steps between clusters (nearest cells) as the edge costs;
//  - the goal is the cost-utility best cell among those whose rays reach the tour's first cluster, scored
//    by that cluster's cells alone (then re-ranked by path gain as above), and the planner commits to it
//    (as `commit`) until it is reached or would expose nothing: re-choosing every step made the tour flip
//    between two clusters and stall on some tuning maps.
// The tour is off by default: on the d1 tuning maps it took more steps than the greedy rule
// (docs/RESULTS.md, "Global tour").
// Three refinements of the greedy rule against the same habit; the end-game lambda and the lookahead are
// on by default, as together they measured best on the 400 d1 tuning maps, and the pocket bonus is off, as
// it measured worse (docs/RESULTS.md, "Tuning"):
//  - `pocket_bonus` b: a viewpoint of an unknown cell is a candidate whose rays would cross it; an unknown
//    cell whose every viewpoint lies within `pocket_radius` steps of the agent is a pocket cell (once the
//    agent walks on, only a walk back exposes it), and counts 1 + b in a candidate's utility. Only
//    candidates within pocket_radius can see one, so only they are re-scored;
//  - `end_lambda`: the lambda once the known exposure (exposed / building cells; the building outline
//    is known a priori) reaches `end_exposure`, for the end game of scattered leftovers;
//  - `lookahead_top_k` L: the L best goals after the path-gain re-ranking get the score of their best second
//    goal added (times `lookahead_weight`): the second goal is one of the path_gain_top_k candidates, its
//    utility without the cells the path to the first would expose, its cost the steps to the first plus
//    the steps from there.
// `switch_margin` m > 0 adds re-planning hysteresis (off by default; docs/RESULTS.md, "Tuning"): the previous
// goal, while it is reachable and would still expose something, is scored by the same rule as this step's
// winner (cell, path-gain or lookahead score) and stays the goal unless the winner's score exceeds it by more
// than m times its magnitude, so near-equal goals on opposite sides cannot take turns.
// `return_weight` w > 0 adds a return-walk cost to the path-gain re-ranking (off by default; docs/RESULTS.md,
// "Tuning"): an unknown cell whose every viewpoint lies within `pocket_radius` steps of the agent (a pocket
// cell, as for the pocket bonus) and that the path to a goal would not expose is left behind by that goal;
// it is charged w * (score(1, d) - score(1, D + b)), what it is worth now (d: steps to its nearest viewpoint)
// less what it is worth after the walk to the goal and back (D: steps to the goal, b: steps from the goal to
// the nearest of the pocket cells' nearest viewpoints), and the goal's path score loses the sum (so the
// lookahead's first goals carry it too).
// `room_factor` f > 0 turns on room awareness (off by default; docs/RESULTS.md, "Tuning"), against rooms looked
// into through their door, left, and walked back to at the end:
//  - a door cell is a reachable known free cell in a gap of at most 4 cells in a straight wall: along one axis
//    its free run ends at known obstacles (jambs) on both sides, and at least one jamb ends a thin wall (the
//    wall goes on beyond it, nothing blocks it across the axis), which keeps a corridor's cross-section whole;
//  - the reachable known free cells split at the door cells into regions (4-connected); a region with at most
//    `room_max_doors` known doors (door segments beside it) is a room, one with more a hub (a corridor);
//  - a started room is a room whose best-scoring candidate would expose at least `room_min_gain` cells;
//  - the focus is the last step's focus room while it is still a started room (so the agent cannot turn back
//    and forth between two rooms at a door); else the agent's own region if it is a started room whose best
//    candidate scores at least f times the best candidate's; else the best-scoring started room whose nearest
//    cell is within `room_radius` steps, however low its score (the exp discount prices a room 13 steps back
//    at e^-3.9 of its cells);
//  - with a focus, the candidates are cut to the focus's cells and the door cells beside it before the
//    path-gain re-ranking and the lookahead, which then run as usual. A focus always holds a candidate that
//    exposes something, so the planner still never stalls.
// `finish_target` T > 0 makes the planner aim at the episode's end (off by default; docs/RESULTS.md, "Tuning"):
// the episode ends once the exposure reaches T, so only the building cells still needed to reach it are worth
// anything. When some of the path-gain goals would expose at least that many cells along their path (the
// rays' optimistic count: unknown cells as open), the nearest of them is the goal (ties: the higher path
// score), whatever the other goals would expose beyond the target.
// `tour_weight` mu > 0 prices the rest of the episode into the choice (on by default, mu 0.03; docs/RESULTS.md,
// "Tuning"), in steps rather than in discounted cells, for the walk back to what a goal leaves behind:
//  - the frontier is cut into clusters of at most `tour_weight_cluster_size` cells and every unknown cell is
//    given to its nearest cluster (as the tour above); a cluster holding at least `tour_weight_min_cells`
//    unknown cells is a stop;
//  - for each of the path-gain goals g, the stops the path to g would expose at least half of are
//    dropped, and the rest are toured from g (nearest neighbour, then 2-opt; edges: shortest-path steps between
//    clusters); C(g) = steps to g + that tour's length;
//  - g's path score, and the second goal's score after it in the lookahead, are multiplied by
//    exp(-mu * (C(g) - min C)), so a goal that leaves a pocket off the way of the rest pays for the detour it
//    implies. It applies in the exp form without the tour only (the factor is a discount by steps, and the
//    tour has its own order); the linear and rate forms and the tour ignore it.
// It then takes the first step of a shortest path. Paths run over known free cells only and obey the
// move rule, so the planner never collides; replanning every step means it reacts to every new cell.
// Ties go to the previous goal, then to the nearer cell, then to the lower cell index, so there is no
// dithering between equal goals. The planner gives up (nullopt) only when no frontier is reachable.
//
// lambda and the form are tuned on training maps (tools: `surveyor tune-frontier`), see docs/RESULTS.md.
#include <cstdint>
#include <optional>
#include <span>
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
  double lambda = 0.3;            // cost weight, tuned on the d1 tuning split (docs/RESULTS.md)
  bool commit = false;            // keep the goal until reached or worthless instead of re-choosing every step
  bool all_cells = true;          // candidates: every reachable known free cell (next-best-view), not just frontiers
  int path_gain_top_k = 32;       // re-rank this many best goals by the cells their whole path would expose
  int tour_cluster_size = 0;      // > 0: head for the first frontier cluster of a global tour (clusters this big)
  int tour_min_gain = 1;          // tour: clusters whose best cell exposes fewer of their cells wait till last
  double pocket_bonus = 0.0;      // > 0: a pocket cell (every viewpoint within pocket_radius) counts 1 + this
  int pocket_radius = 6;          // pocket: steps from the agent that hold every cell seeing the unknown cell
  double end_lambda = 0.1;        // >= 0: the lambda once the known exposure reaches end_exposure (< 0: off)
  double end_exposure = 0.9;      // end game: known exposure (exposed / building cells) at which end_lambda applies
  int lookahead_top_k = 4;        // > 0: re-rank this many best goals by the best second goal after them
  double lookahead_weight = 1.0;  // lookahead: weight of the second goal's score
  double switch_margin = 0.0;     // > 0: keep the previous goal unless the best beats it by this (relative)
  double return_weight = 0.0;     // > 0: lookahead goals pay for the pocket cells they leave behind (walk back)
  double room_factor = 0.0;       // > 0: finish the started room while its best goal scores this much of the best
  int room_radius = 6;            // rooms: a room whose nearest cell is this many steps away counts as started
  int room_min_gain = 4;          // rooms: a started room's best goal must expose at least this many cells
  int room_max_doors = 2;         // rooms: a region with more known doors is a hub (a corridor), not a room
  double finish_target = 0.0;     // > 0: the episode's target exposure; the nearest goal that would finish it wins
  double tour_weight = 0.03;      // > 0: path-gain goals lose exp(-this * the extra steps of the tour they leave)
  int tour_weight_cluster_size = 16;  // tour weight: frontier clusters of at most this many cells
  int tour_weight_min_cells = 30;     // tour weight: clusters holding fewer unknown cells are not tour stops
};

class FrontierPlanner final : public Planner {
 public:
  // Throws std::invalid_argument for a negative lambda, path_gain_top_k, tour_cluster_size, pocket_bonus,
  // pocket_radius, lookahead_top_k, lookahead_weight, switch_margin, return_weight, room_factor, room_radius or
  // room_min_gain, a tour_min_gain or room_max_doors under 1, an end_exposure or finish_target outside [0, 1], or
  // a NaN end_lambda.
  explicit FrontierPlanner(const FrontierConfig& config);

  [[nodiscard]] std::string name() const override;
  void reset() override {
    previous_goal_ = -1;
    focus_cell_ = -1;
  }
  std::optional<int> act(const PlannerInput& input) override;

  // Utility of standing at cell i (exposed for tests and tools).
  [[nodiscard]] int utility(const PlannerInput& input, int i);
  // The goal chosen by the last act() call, -1 if none.
  [[nodiscard]] int last_goal() const { return previous_goal_; }
  // The planner's candidate goals at this state, best first: the goal act() would choose, then the others
  // in the order of the rule that ranked them last (lookahead, then path gain, then cell score), at most
  // `count` cells. The ranking forgets the previous goal first (reset()), so it depends on the state alone
  // (the goal action space replays episodes and must rank the same). Empty when nothing is reachable.
  [[nodiscard]] std::vector<int> ranked_goals(const PlannerInput& input, int count);
  // Replaces the cost weights (config lambda and end_lambda; throws std::invalid_argument for a lambda that
  // is not >= 0 or a NaN end_lambda). Nothing the planner keeps between steps (the view cache, the tour
  // weight's stops) depends on them, so one planner ranks under several lambdas (the planner actions,
  // common/rl/goal_actions.hpp) at the cost of the scoring alone, and ranks as a planner built with them.
  void set_cost_weights(double lambda, double end_lambda);
  [[nodiscard]] double lambda() const { return config_.lambda; }
  [[nodiscard]] double end_lambda() const { return config_.end_lambda; }

 private:
  [[nodiscard]] double score(double utility, int cost) const;
  // Whether the tour weight applies (the exp form, no tour).
  [[nodiscard]] bool prices_tour() const {
    return config_.tour_weight > 0.0 && config_.mode == FrontierMode::kCostUtility &&
           config_.form == CostUtilityForm::kExp && config_.tour_cluster_size == 0;
  }
  void begin_count(const sim::KnowledgeMap& k);        // starts a fresh "each cell once" count
  int count_from(const PlannerInput& input, int i);    // adds the unknown cells rays from i would cross
  int cell_utility(const PlannerInput& input, int i);  // begin_count + count_from (utility() within a step)
  // The unknown cells the rays from i cross, in casting order (repeats kept). Cast once and kept across
  // steps: while the knowledge only refines (unknown cells become known, known cells stay), a cast changes
  // only if one of its unknown cells became known (rays stop at obstacles alone, and every cell a ray
  // crosses before its end is either known, so unchanged, or unknown, so listed), so an entry whose cells
  // are all still unknown is what a fresh cast would give; if the cells that became known all became free
  // (a free cell does not stop a ray), the fresh cast is the entry less those cells, and only a new obstacle
  // among them needs the cast again. begin_view starts a step and drops every entry
  // when the knowledge did more than refine (a new episode, a re-synthesised map) or the sensor changed.
  void begin_view(const PlannerInput& input);
  [[nodiscard]] std::span<const int> unknown_in_view(const PlannerInput& input, int i);
  // The pocket-weighted utility of what count_from counted since begin_count.
  [[nodiscard]] double weighted(int gain) const { return gain + config_.pocket_bonus * pockets_; }
  double path_utility(const PlannerInput& input, int goal);
  // Lookahead: score of the best second goal among candidates_[0..n) after `goal`, with the cells the path
  // to `goal` would expose (marked in virtual_) already known.
  double second_goal_score(const PlannerInput& input, int goal, std::size_t n);
  // The path-gain score of `goal`, less the return-walk cost of the pocket cells (pocket_cells_) it leaves;
  // `gain` (if given) gets the cells the path would expose.
  double path_score(const PlannerInput& input, int goal, double* gain = nullptr);
  // Pocket bonus: the candidate pass that follows records each unknown cell's farthest viewpoint.
  void begin_pockets(const sim::KnowledgeMap& k);
  enum class PocketPass {
    kOff,     // count_from counts unknown cells only
    kRecord,  // ... and records, per crossed cell, the distance of the candidate it is counted from
    kCount,   // ... and counts the pocket cells among them (pockets_)
  };
  // Rooms: splits the reachable known free cells into regions at door cells (region_, door_) and returns the
  // region whose goals this step is kept to (-1: none), chosen from candidates_.
  int focus_room(const PlannerInput& input, double best_score);
  [[nodiscard]] bool is_door(const sim::KnowledgeMap& k, int x, int y) const;
  // Tour mode: builds clusters_, labels unknown cells, and returns the first cluster of the tour (-1: none).
  int tour_first_cluster(const PlannerInput& input);
  void build_clusters(const sim::KnowledgeMap& k, int max_cells);
  void order_tour(int n);
  // cluster_field_[a]: the distances from the cells of cluster nodes[a]; edge_[a * n + b]: the steps from
  // cluster nodes[a] to the nearest cell of cluster nodes[b] (int32 max: unreachable). The tour and the tour
  // weight's stops share it.
  void cluster_fields_and_edges(const std::vector<int>& nodes);  // on moves_
  // Tour weight: clusters, stops and their distance fields for this step (tour_stops_ empty: none), kept from
  // the last step when they are still what they would be (stops_version_).
  void begin_tour_to_go(const sim::KnowledgeMap& k, Cell agent);
  // Tour weight: steps from `goal` over the stops the cells in virtual_cells_ (the path to goal) leave.
  std::int64_t tour_to_go(int goal);

  struct Candidate {
    double score;
    int cell;
    double factor = 1.0;  // tour weight: the factor the path-gain score was priced by
  };
  struct ClusterGain {  // tour mode: a candidate cell's rays would cross `gain` unknown cells of `cluster`
    int cell;
    int cluster;
    int gain;
  };

  FrontierConfig config_;
  MoveMask moves_;  // the moves of this step's knowledge (act())
  DistanceField field_;
  std::vector<std::uint32_t> view_step_;   // per origin cell: the view_generation_ its entry was cast in
  std::vector<std::uint32_t> view_begin_;  // ... and its cells, view_cells_[begin, end)
  std::vector<std::uint32_t> view_end_;
  std::vector<int> view_cells_;
  std::uint32_t view_generation_ = 0;
  std::vector<std::uint8_t> view_knowledge_;  // the knowledge of the last begin_view
  std::vector<std::uint8_t> view_blockers_;   // ... and its PlannerInput::view_blockers
  std::uint64_t knowledge_version_ = 0;       // begin_view counts every change of the knowledge
  int view_width_ = 0;
  sim::SensorConfig view_sensor_{};
  std::vector<std::uint32_t> stamp_;  // per-cell mark so each utility counts a cell once
  std::uint32_t stamp_value_ = 0;
  double lambda_ = 0.0;                  // the lambda of this step (end_lambda in the end game)
  std::vector<std::int32_t> far_;        // pocket bonus: per unknown cell, its farthest viewpoint's distance
  std::vector<std::uint32_t> far_step_;  // the step far_ was written at (so it needs no clearing)
  std::uint32_t step_ = 0;
  std::vector<std::int32_t> near_;       // per unknown cell, its nearest viewpoint's distance (written with far_)
  std::vector<std::int32_t> near_cell_;  // ... and that viewpoint
  std::vector<int> recorded_;            // the unknown cells the record pass saw this step
  std::vector<int> pocket_cells_;        // return-walk cost: the pocket cells of this step
  std::vector<int> viewpoints_;          // ... their nearest viewpoints
  DistanceField pocket_field_;           // ... and the distances from those viewpoints
  int pockets_ = 0;                      // pocket cells among those count_from counted since begin_count
  PocketPass pocket_pass_ = PocketPass::kOff;
  DistanceField second_field_;         // lookahead: distances from a first goal
  std::vector<std::uint8_t> virtual_;  // lookahead: 1 for a cell the path to the first goal would expose
  std::vector<int> virtual_cells_;     // lookahead: those cells (to clear virtual_)
  bool collect_virtual_ = false;       // count_from also appends what it counts to virtual_cells_
  std::vector<Candidate> candidates_;
  std::vector<double> path_gains_;  // finish_target: the path gain of candidates_[0..path_top) this step
  // ranked_goals: act() ranks its candidates into ranking_ (at most ranking_count_; 0 = not asked, the
  // usual act() does no extra work); lookahead_scores_ are the lookahead's first goals with their scores.
  void rank_candidates(int best, std::size_t path_top);
  std::size_t ranking_count_ = 0;
  std::vector<int> ranking_;
  std::vector<Candidate> lookahead_scores_;
  std::vector<int> path_;
  // Rooms mode buffers (reused between steps).
  std::vector<std::int32_t> region_;       // per cell: region id of a reachable non-door free cell, else -1
  std::vector<std::uint8_t> door_;         // per cell: 1 for a reachable door cell
  std::vector<int> door_cells_;            // the door cells of this step
  std::vector<std::int32_t> region_near_;  // per region: steps from the agent to its nearest cell
  std::vector<int> region_doors_;          // per region: door segments beside it
  std::vector<int> region_best_;           // per region: its best-scoring candidate (-1: none)
  std::vector<double> region_score_;       // ... and that score
  std::vector<int> region_last_segment_;   // per region: the last door segment counted beside it
  int focus_cell_ = -1;                    // a cell of the last step's focus room (-1: none)
  int previous_goal_ = -1;

  // Tour mode buffers (reused between steps).
  std::vector<int> cluster_of_;               // per cell: frontier cluster of a frontier cell or unknown cell
  std::vector<std::vector<int>> clusters_;    // frontier cells of each cluster
  std::vector<int> cluster_gain_;             // best single-cell gain of each cluster
  std::vector<int> count_;                    // per cluster scratch count
  std::vector<int> touched_;                  // clusters counted by the current candidate
  std::vector<DistanceField> cluster_field_;  // distances from each cluster's cells
  std::vector<int> tour_nodes_;               // clusters in the tour, in order
  std::vector<std::int32_t> edge_;            // [n * n] cluster-to-cluster steps
  std::vector<std::int32_t> start_edge_;      // [n] agent-to-cluster steps
  std::vector<int> queue_;
  std::vector<ClusterGain> gains_;  // every (candidate, cluster) pair with a gain, candidates by distance
  // Tour weight buffers.
  std::vector<int> tour_stops_;           // clusters that are stops this step
  std::vector<int> stop_cells_;           // per stop: its unknown cells
  std::vector<int> stop_covered_;         // per stop: of them, on the path of the goal being priced
  std::vector<int> stop_order_;           // scratch: the tour order of the stops left
  std::vector<int> cluster_stop_;         // per cluster: its stop index (-1: not a stop)
  std::vector<std::int64_t> tour_costs_;  // per path-gain goal: steps to it plus its tour
  // The stops, their fields and edges depend only on the knowledge and on which cells are reachable, so a step
  // with the knowledge of the last begin_tour_to_go and the agent still in its component (a move through known
  // space: about a third of an episode's moves) reuses them.
  std::uint64_t stops_version_ = 0;  // knowledge_version_ when they were built (0: never)
  int stops_agent_ = -1;             // a cell of the component they were built for
};

}  // namespace surveyor::planning
