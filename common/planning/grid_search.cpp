#include "common/planning/grid_search.hpp"

#include <stdexcept>

#include "common/grid/moves.hpp"

namespace surveyor::planning {
namespace {

// Move rule on the knowledge map: the target and, for diagonals, both orthogonal cells must be known free.
bool known_move_allowed(const sim::KnowledgeMap& k, Cell from, int action) {
  const int dx = kMoveDx[static_cast<std::size_t>(action)];
  const int dy = kMoveDy[static_cast<std::size_t>(action)];
  const int tx = from.x + dx;
  const int ty = from.y + dy;
  if (tx < 0 || ty < 0 || tx >= k.width() || ty >= k.height()) return false;
  if (k.at(tx, ty) != sim::kFreeValue) return false;
  if (dx != 0 && dy != 0) return k.at(tx, from.y) == sim::kFreeValue && k.at(from.x, ty) == sim::kFreeValue;
  return true;
}

}  // namespace

void DistanceField::compute(const sim::KnowledgeMap& knowledge, Cell from) {
  single_.assign(1, from.y * knowledge.width() + from.x);
  compute_multi(knowledge, single_);
  from_ = from;
}

void DistanceField::compute_multi(const sim::KnowledgeMap& knowledge, const std::vector<int>& sources) {
  if (sources.empty()) throw std::logic_error("DistanceField: no source cell");
  const int w = knowledge.width();
  const int h = knowledge.height();
  from_ = Cell{sources.front() % w, sources.front() / w};
  dist_.assign(static_cast<std::size_t>(w * h), kUnreachable);
  order_.clear();
  for (const int start : sources) {
    if (dist_[static_cast<std::size_t>(start)] == 0) continue;
    dist_[static_cast<std::size_t>(start)] = 0;
    order_.push_back(start);
  }
  // The move rule of known_move_allowed, inlined on the raw cells: this search runs several times a step
  // (the agent's field, the lookahead's first goals, the tour weight's stops) and is most of a step's time.
  const std::uint8_t* v = knowledge.values();
  auto is_free = [v](int cell) { return v[cell] == sim::kFreeValue; };
  for (std::size_t head = 0; head < order_.size(); ++head) {
    const int i = order_[head];
    const int x = i % w, y = i / w;
    const std::int32_t d = dist_[static_cast<std::size_t>(i)] + 1;
    for (int a = 0; a < kNumMoves; ++a) {
      const int dx = kMoveDx[static_cast<std::size_t>(a)], dy = kMoveDy[static_cast<std::size_t>(a)];
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const int ni = ny * w + nx;
      // Reached already: skip the map look-ups (the order of the pushes is that of checking them first).
      if (dist_[static_cast<std::size_t>(ni)] != kUnreachable || !is_free(ni)) continue;
      if (dx != 0 && dy != 0 && !(is_free(y * w + nx) && is_free(ny * w + x))) continue;
      dist_[static_cast<std::size_t>(ni)] = d;
      order_.push_back(ni);
    }
  }
}

template <typename OnStep>
void DistanceField::walk_back(const sim::KnowledgeMap& knowledge, Cell goal, OnStep&& on_step) const {
  const int w = knowledge.width();
  if (goal == from_ || distance(goal.y * w + goal.x) == kUnreachable) {
    throw std::logic_error("DistanceField: path goal is the start or unreachable");
  }
  // Walk back from the goal along strictly decreasing distances; moves are reversible, so the reverse
  // of an allowed move is allowed too. The fixed action order makes the path deterministic.
  Cell c = goal;
  while (true) {
    const std::int32_t d = distance(c.y * w + c.x);
    bool stepped = false;
    for (int a = 0; a < kNumMoves && !stepped; ++a) {
      const Cell p = move_target(c, a);
      if (p.x < 0 || p.y < 0 || p.x >= w || p.y >= knowledge.height()) continue;
      if (distance(p.y * w + p.x) != d - 1 || !known_move_allowed(knowledge, c, a)) continue;
      on_step(p, (a + 4) % kNumMoves);  // the step p -> c is the reverse of c -> p
      if (d == 1) return;
      c = p;
      stepped = true;
    }
    if (!stepped) throw std::logic_error("DistanceField: distance field is stale");
  }
}

int DistanceField::first_action_towards(const sim::KnowledgeMap& knowledge, Cell goal) const {
  int action = -1;
  walk_back(knowledge, goal, [&](Cell, int a) { action = a; });
  return action;
}

void DistanceField::path_from_goal(const sim::KnowledgeMap& knowledge, Cell goal, std::vector<int>& cells) const {
  cells.clear();
  const int w = knowledge.width();
  cells.push_back(goal.y * w + goal.x);
  walk_back(knowledge, goal, [&](Cell previous, int) {
    if (previous != from_) cells.push_back(previous.y * w + previous.x);
  });
}

bool is_frontier(const sim::KnowledgeMap& k, int x, int y) {
  if (k.at(x, y) != sim::kFreeValue) return false;
  return (x > 0 && k.at(x - 1, y) == sim::kUnknownValue) ||
         (x + 1 < k.width() && k.at(x + 1, y) == sim::kUnknownValue) ||
         (y > 0 && k.at(x, y - 1) == sim::kUnknownValue) ||
         (y + 1 < k.height() && k.at(x, y + 1) == sim::kUnknownValue);
}

}  // namespace surveyor::planning
