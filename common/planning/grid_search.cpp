#include "common/planning/grid_search.hpp"

#include <array>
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

void MoveMask::compute(const sim::KnowledgeMap& knowledge) {
  // known_move_allowed for every cell and action at once, on a copy of the map's "known free" bits with a
  // one-cell border of non-free, so the bounds checks vanish and the row loop has no branches (vectorised).
  width_ = knowledge.width();
  height_ = knowledge.height();
  const int pw = width_ + 2;
  free_.assign(static_cast<std::size_t>(pw * (height_ + 2)), 0);
  const std::uint8_t* v = knowledge.values();
  for (int y = 0; y < height_; ++y) {
    std::uint8_t* row = free_.data() + static_cast<std::ptrdiff_t>((y + 1) * pw + 1);
    const std::uint8_t* src = v + static_cast<std::ptrdiff_t>(y * width_);
    for (int x = 0; x < width_; ++x) row[x] = src[x] == sim::kFreeValue ? 1 : 0;
  }
  mask_.resize(static_cast<std::size_t>(width_ * height_));
  static_assert(kMoveDx == std::array<int, kNumMoves>{0, 1, 1, 1, 0, -1, -1, -1} &&
                    kMoveDy == std::array<int, kNumMoves>{-1, -1, 0, 1, 1, 1, 0, -1},
                "the bit order below is the action order N, NE, E, SE, S, SW, W, NW");
  for (int y = 0; y < height_; ++y) {
    const std::uint8_t* c = free_.data() + static_cast<std::ptrdiff_t>((y + 1) * pw + 1);
    const std::uint8_t* up = c - pw;
    const std::uint8_t* down = c + pw;
    std::uint8_t* out = mask_.data() + static_cast<std::ptrdiff_t>(y * width_);
    for (int x = 0; x < width_; ++x) {
      const unsigned n = up[x];
      const unsigned e = c[x + 1];
      const unsigned s = down[x];
      const unsigned w = c[x - 1];
      // A diagonal needs its target and both orthogonal cells free.
      out[x] = static_cast<std::uint8_t>(n | (up[x + 1] & n & e) << 1U | e << 2U | (down[x + 1] & e & s) << 3U |
                                         s << 4U | (down[x - 1] & s & w) << 5U | w << 6U | (up[x - 1] & w & n) << 7U);
    }
  }
}

void DistanceField::compute(const sim::KnowledgeMap& knowledge, Cell from) {
  own_moves_.compute(knowledge);
  compute(own_moves_, from);
}

void DistanceField::compute_multi(const sim::KnowledgeMap& knowledge, const std::vector<int>& sources) {
  own_moves_.compute(knowledge);
  compute_multi(own_moves_, sources);
}

void DistanceField::compute(const MoveMask& moves, Cell from) {
  single_.assign(1, from.y * moves.width() + from.x);
  compute_multi(moves, single_);
  from_ = from;
}

void DistanceField::compute_multi(const MoveMask& moves, const std::vector<int>& sources) {
  if (sources.empty()) throw std::logic_error("DistanceField: no source cell");
  const int w = moves.width();
  from_ = Cell{sources.front() % w, sources.front() / w};
  dist_.assign(static_cast<std::size_t>(w * moves.height()), kUnreachable);
  order_.clear();
  for (const int start : sources) {
    if (dist_[static_cast<std::size_t>(start)] == 0) continue;
    dist_[static_cast<std::size_t>(start)] = 0;
    order_.push_back(start);
  }
  std::array<int, kNumMoves> offset{};
  for (int a = 0; a < kNumMoves; ++a)
    offset[static_cast<std::size_t>(a)] =
        kMoveDy[static_cast<std::size_t>(a)] * w + kMoveDx[static_cast<std::size_t>(a)];
  for (std::size_t head = 0; head < order_.size(); ++head) {
    const int i = order_[head];
    const std::uint8_t m = moves.moves(i);
    const std::int32_t d = dist_[static_cast<std::size_t>(i)] + 1;
    for (int a = 0; a < kNumMoves; ++a) {
      if ((m & (1U << a)) == 0) continue;
      const int ni = i + offset[static_cast<std::size_t>(a)];
      if (dist_[static_cast<std::size_t>(ni)] != kUnreachable) continue;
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
