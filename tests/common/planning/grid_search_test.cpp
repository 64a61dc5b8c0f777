#include "common/planning/grid_search.hpp"

#include <gtest/gtest.h>

#include <random>

#include "common/grid/moves.hpp"

namespace surveyor::planning {
namespace {

// The move rule written out cell by cell: the target known free and, for a diagonal, both orthogonal cells.
bool allowed(const sim::KnowledgeMap& k, int x, int y, int action) {
  const int dx = kMoveDx[static_cast<std::size_t>(action)];
  const int dy = kMoveDy[static_cast<std::size_t>(action)];
  auto free = [&](int cx, int cy) {
    return cx >= 0 && cy >= 0 && cx < k.width() && cy < k.height() && k.at(cx, cy) == sim::kFreeValue;
  };
  return free(x + dx, y + dy) && (dx == 0 || dy == 0 || (free(x + dx, y) && free(x, y + dy)));
}

// A w x h building with random walls, of which a random share is known.
sim::KnowledgeMap random_knowledge(int w, int h, double wall_share, double known_share, std::mt19937& rng) {
  Map truth;
  truth.width = w;
  truth.height = h;
  truth.obstacle.assign(static_cast<std::size_t>(w * h), 0);
  truth.building.assign(static_cast<std::size_t>(w * h), 1);
  std::bernoulli_distribution wall(wall_share);
  for (auto& o : truth.obstacle) o = wall(rng) ? 1 : 0;
  sim::KnowledgeMap k(truth);
  std::bernoulli_distribution known(known_share);
  for (int i = 0; i < w * h; ++i) {
    if (known(rng)) k.reveal(i, truth.obstacle[static_cast<std::size_t>(i)] != 0);
  }
  return k;
}

TEST(MoveMask, AllowsExactlyTheMovesOfTheMoveRuleInEveryCellBordersIncluded) {
  std::mt19937 rng(7);
  MoveMask mask;  // reused across sizes, as the planner reuses it
  for (const auto& [w, h] : {std::pair{1, 1}, {1, 9}, {9, 1}, {2, 2}, {17, 5}, {64, 62}, {33, 80}}) {
    for (const double known : {0.3, 0.8, 1.0}) {
      const sim::KnowledgeMap k = random_knowledge(w, h, 0.25, known, rng);
      mask.compute(k);
      ASSERT_EQ(mask.width(), w);
      ASSERT_EQ(mask.height(), h);
      int allowed_moves = 0;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          for (int a = 0; a < kNumMoves; ++a) {
            const bool expected = allowed(k, x, y, a);
            allowed_moves += expected ? 1 : 0;
            ASSERT_EQ((mask.moves(y * w + x) >> a & 1U) != 0, expected)
                << w << " x " << h << ", known " << known << ", cell (" << x << ", " << y << "), action " << a;
          }
        }
      }
      if (w * h > 100) {
        EXPECT_GT(allowed_moves, 0);  // the comparison saw allowed moves, not only refusals
      }
    }
  }
}

}  // namespace
}  // namespace surveyor::planning
