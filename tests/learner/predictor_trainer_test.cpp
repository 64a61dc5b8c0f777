// The predictor trainer's per-cell loss: which cells each loss_cells mode counts and their weights, by hand.
#include <gtest/gtest.h>

#include <array>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/predict/dataset.hpp"

#include "learner/predictor_trainer.hpp"

namespace surveyor::learner {
namespace {

TEST(PredictorCellLoss, EachModeCountsItsCellsWithObservedAndObstacleWeightsMultiplied) {
  PredictorTrainConfig c;
  c.observed_weight = 0.1F;
  c.obstacle_weight = 4.0F;
  // (in building, observed, obstacle) -> counted, weight
  struct Case {
    LossCells mode;
    bool inside, observed, wall;
    bool counted;
    float weight;
  };
  const Case cases[] = {
      {LossCells::kUnobserved, true, false, false, true, 1.0F},  // unobserved free
      {LossCells::kUnobserved, true, false, true, true, 4.0F},   // unobserved wall
      {LossCells::kUnobserved, true, true, true, false, 0.0F},   // observed: not counted
      {LossCells::kUnobserved, false, true, true, false, 0.0F},  // outside the building
      {LossCells::kBuilding, true, false, true, true, 4.0F},     // unobserved wall
      {LossCells::kBuilding, true, true, false, true, 0.1F},     // observed free
      {LossCells::kBuilding, true, true, true, true, 0.4F},      // observed wall: 0.1 * 4
      {LossCells::kBuilding, false, true, true, false, 0.0F},    // outside
      {LossCells::kAll, false, true, true, true, 0.4F},          // outside, known obstacle
      {LossCells::kAll, true, false, false, true, 1.0F},
  };
  for (const Case& k : cases) {
    const CellLoss l = cell_loss(k.mode, c, k.inside, k.observed, k.wall);
    EXPECT_EQ(l.counted, k.counted) << static_cast<int>(k.mode) << k.inside << k.observed << k.wall;
    EXPECT_FLOAT_EQ(l.weight, k.weight) << static_cast<int>(k.mode) << k.inside << k.observed << k.wall;
  }
  EXPECT_EQ(parse_loss_cells("building"), LossCells::kBuilding);
  try {
    (void)parse_loss_cells("walls");
    ADD_FAILURE() << "walls accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("loss_cells = 'walls'"), std::string::npos) << e.what();
  }
}

// orient_batch: one orientation per batch (so the batch pads to ~its largest map), square maps untouched, and
// the 8 symmetries stay uniform for a sample after the first non-square one.
TEST(PredictorOrientBatch, NonSquareSamplesTakeTheFirstOnesOrientationAndSymmetriesStayUniform) {
  // Stride 4: (7, 9) pads to 8 x 12, (62, 64) to 64 x 64 (a square: left alone, as d1's maps).
  const std::vector<std::pair<int, int>> sizes{{62, 64}, {30, 20}, {12, 40}, {7, 9}, {50, 50}};
  std::array<std::array<int, predict::kSymmetries>, 3> counts{};  // samples 2, 3 and 4: final symmetry histogram
  for (int s0 = 0; s0 < predict::kSymmetries; ++s0) {
    for (int s1 = 0; s1 < predict::kSymmetries; ++s1) {
      for (int s2 = 0; s2 < predict::kSymmetries; ++s2) {
        std::vector<int> sym{s0, s1, s2, s2, s2};
        orient_batch(sizes, 4, sym);
        EXPECT_EQ(sym[0], s0);  // pads to a square: left alone
        EXPECT_EQ(sym[1], s1);  // the first non-square sample sets the orientation
        EXPECT_EQ(sym[4], s2);  // square
        const auto [w1, h1] = predict::symmetric_size(30, 20, sym[1]);
        for (std::size_t k : {std::size_t{2}, std::size_t{3}}) {
          const auto [w, h] = predict::symmetric_size(sizes[k].first, sizes[k].second, sym[k]);
          EXPECT_EQ(w > h, w1 > h1) << s0 << s1 << s2 << " sample " << k;
          EXPECT_TRUE(sym[k] == s2 || sym[k] == (s2 ^ 1)) << sym[k];
          ++counts[k - 2][static_cast<std::size_t>(sym[k])];
        }
        ++counts[2][static_cast<std::size_t>(sym[4])];
      }
    }
  }
  for (const auto& histogram : counts) {
    for (int n : histogram) EXPECT_EQ(n, predict::kSymmetries * predict::kSymmetries);  // 512 draws / 8
  }
  std::vector<int> two{0, 1};
  EXPECT_THROW(orient_batch(std::vector<std::pair<int, int>>{{3, 4}}, 4, two), std::invalid_argument);
  std::vector<int> one{0};
  EXPECT_THROW(orient_batch(std::vector<std::pair<int, int>>{{3, 4}}, 0, one), std::invalid_argument);
}

// size_buckets: samples grouped by (long, short) padded side, rotations of a map in the same bucket.
TEST(PredictorSizeBuckets, SamplesGroupByPaddedLongAndShortSide) {
  predict::Dataset d;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{30, 20}, {20, 31}, {40, 10}, {8, 8}}) {
    Map m;
    m.width = w;
    m.height = h;
    d.maps.push_back(m);
  }
  for (int map : {0, 1, 2, 3, 1, 0}) {
    predict::Sample sample;
    sample.map = map;
    d.samples.push_back(sample);
  }
  const SizeBuckets b = size_buckets(d, 16);  // 30x20 and 20x31 -> 32x32; 40x10 -> 48x16; 8x8 -> 16x16
  ASSERT_EQ(b.sides.size(), 3U);
  EXPECT_EQ(b.sides[0], std::make_pair(32, 32));
  EXPECT_EQ(b.sides[1], std::make_pair(48, 16));
  EXPECT_EQ(b.sides[2], std::make_pair(16, 16));
  EXPECT_EQ(b.members[0], (std::vector<std::size_t>{0, 1, 4, 5}));
  EXPECT_EQ(b.members[1], (std::vector<std::size_t>{2}));
  EXPECT_EQ(b.members[2], (std::vector<std::size_t>{3}));
  EXPECT_EQ(b.bucket_of, (std::vector<std::uint32_t>{0, 0, 1, 2, 0, 0}));
  EXPECT_THROW((void)size_buckets(d, 0), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::learner
