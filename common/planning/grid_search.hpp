#pragma once
// Shortest paths on the known map: breadth-first search from the agent over known free cells with the
// simulator's move rule (8 neighbours, no corner cutting, unknown cells treated as blocked). Every move
// costs one step, diagonal or not, which is exactly the quantity the paper measures.
#include <cstdint>
#include <optional>
#include <vector>

#include "common/grid/map.hpp"
#include "common/sim/knowledge.hpp"

namespace surveyor::planning {

// The moves the move rule allows out of every cell of a knowledge map (bit a: action a). A search reads one
// byte per cell instead of testing up to three cells per move; computed once, it serves every search on the
// same knowledge (the frontier planner runs several a step).
class MoveMask {
 public:
  void compute(const sim::KnowledgeMap& knowledge);
  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] std::uint8_t moves(int i) const { return mask_[static_cast<std::size_t>(i)]; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> mask_;
  std::vector<std::uint8_t> free_;  // compute()'s scratch: known free cells, bordered
};

class DistanceField {
 public:
  static constexpr std::int32_t kUnreachable = -1;

  // Recomputes distances from `from`; buffers are reused between calls.
  void compute(const sim::KnowledgeMap& knowledge, Cell from);
  // Distances to the nearest of several source cells (indices of known free cells, at least one). The
  // path functions below need a single-source field.
  void compute_multi(const sim::KnowledgeMap& knowledge, const std::vector<int>& sources);
  // The same on the moves of a knowledge map computed beforehand (`moves` must be of the current knowledge).
  void compute(const MoveMask& moves, Cell from);
  void compute_multi(const MoveMask& moves, const std::vector<int>& sources);

  [[nodiscard]] std::int32_t distance(int i) const { return dist_[static_cast<std::size_t>(i)]; }
  // Cells in order of increasing distance (BFS order), `from` first.
  [[nodiscard]] const std::vector<int>& order() const { return order_; }
  // The first action of a shortest path from `from` to `goal` (reachable, != from).
  [[nodiscard]] int first_action_towards(const sim::KnowledgeMap& knowledge, Cell goal) const;
  // The cells of that shortest path, goal first, ending with the cell next to `from` (from excluded).
  void path_from_goal(const sim::KnowledgeMap& knowledge, Cell goal, std::vector<int>& cells) const;

 private:
  // Calls on_step(previous cell, action previous -> next) for each step of the path, goal end first.
  template <typename OnStep>
  void walk_back(const sim::KnowledgeMap& knowledge, Cell goal, OnStep&& on_step) const;

  Cell from_;
  MoveMask own_moves_;       // the knowledge overloads' mask
  std::vector<int> single_;  // compute()'s one source
  std::vector<std::int32_t> dist_;
  std::vector<int> order_;
};

// True for a known free cell with an unknown 4-neighbour. (4-neighbours, not 8: the axis ray always
// exposes them, so standing on a frontier cell is guaranteed to expose something.)
[[nodiscard]] bool is_frontier(const sim::KnowledgeMap& knowledge, int x, int y);

}  // namespace surveyor::planning
