// Thresholds, overlay, the metrics (by hand on a small map) and the δ tuner.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/models/map_predictor.hpp"
#include "common/models/model_io.hpp"
#include "common/predict/evaluate.hpp"
#include "common/predict/metrics.hpp"
#include "common/predict/predictor.hpp"
#include "common/predict/threshold.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::predict {
namespace {

using models::kCellAgent;
using models::kCellFree;
using models::kCellObstacle;
using models::kCellUnknown;

TEST(Threshold, FollowsThePapersFormulaIncludingTheBoundaries) {
  const Thresholds t{.delta_free = 0.5, .delta_obstacle = 0.5};  // free if p <= 0.25, obstacle if p >= 0.75
  EXPECT_EQ(threshold_cell(0.0F, t), kCellFree);
  EXPECT_EQ(threshold_cell(0.25F, t), kCellFree);
  EXPECT_EQ(threshold_cell(0.2501F, t), kCellUnknown);
  EXPECT_EQ(threshold_cell(0.5F, t), kCellUnknown);
  EXPECT_EQ(threshold_cell(0.7499F, t), kCellUnknown);
  EXPECT_EQ(threshold_cell(0.75F, t), kCellObstacle);
  EXPECT_EQ(threshold_cell(1.0F, t), kCellObstacle);
  // The paper's D1 values: free if p <= 0.035, obstacle if p >= 0.975.
  const Thresholds paper{.delta_free = 0.93, .delta_obstacle = 0.95};
  EXPECT_NEAR(paper.free_at_most(), 0.035, 1e-12);
  EXPECT_NEAR(paper.obstacle_at_least(), 0.975, 1e-12);
  EXPECT_EQ(threshold_cell(0.03F, paper), kCellFree);
  EXPECT_EQ(threshold_cell(0.04F, paper), kCellUnknown);
  EXPECT_EQ(threshold_cell(0.97F, paper), kCellUnknown);
  EXPECT_EQ(threshold_cell(0.98F, paper), kCellObstacle);
  // delta = 0 decides every cell; delta = 1 decides only certain ones.
  const Thresholds none{.delta_free = 0.0, .delta_obstacle = 0.0};
  EXPECT_EQ(threshold_cell(0.49F, none), kCellFree);
  EXPECT_EQ(threshold_cell(0.51F, none), kCellObstacle);
  const Thresholds all{.delta_free = 1.0, .delta_obstacle = 1.0};
  EXPECT_EQ(threshold_cell(1e-6F, all), kCellUnknown);
  EXPECT_EQ(threshold_cell(0.0F, all), kCellFree);
  const std::vector<float> p{0.1F, 0.5F, 0.9F};
  std::vector<std::uint8_t> out(3);
  threshold(p, t, out);
  EXPECT_EQ(out, (std::vector<std::uint8_t>{kCellFree, kCellUnknown, kCellObstacle}));
  std::vector<std::uint8_t> short_out(2);
  EXPECT_THROW(threshold(p, t, short_out), std::invalid_argument);
}

TEST(Threshold, RejectsDeltasOutsideZeroOneNamingTheField) {
  EXPECT_NO_THROW(validate(Thresholds{0.0, 1.0}, "test"));
  for (const auto& [t, field] :
       {std::pair{Thresholds{1.5, 0.5}, "delta_free"}, std::pair{Thresholds{0.5, -0.1}, "delta_obstacle"},
        std::pair{Thresholds{std::nan(""), 0.5}, "delta_free"}}) {
    try {
      validate(t, "src");
      ADD_FAILURE() << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("src"), std::string::npos) << e.what();
    }
  }
}

TEST(Threshold, MetadataRoundTripsAndBadValuesNameTheKey) {
  nn::Metadata m;
  EXPECT_FALSE(has_thresholds(m));
  write_thresholds(Thresholds{0.93, 0.995}, m);
  ASSERT_TRUE(has_thresholds(m));
  const Thresholds t = read_thresholds(m, "ckpt");
  EXPECT_EQ(t.delta_free, 0.93);
  EXPECT_EQ(t.delta_obstacle, 0.995);
  m["predictor.delta_obstacle"] = "0.9x";
  EXPECT_THROW({ (void)read_thresholds(m, "ckpt"); }, std::runtime_error);
  m["predictor.delta_obstacle"] = "2";
  try {
    (void)read_thresholds(m, "ckpt.safetensors");
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("delta_obstacle"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ckpt.safetensors"), std::string::npos) << e.what();
  }
}

TEST(Overlay, ObservedCellsWinAndUnknownOnesKeepThePrediction) {
  const std::vector<std::uint8_t> observed{kCellUnknown, kCellFree, kCellObstacle, kCellAgent, kCellUnknown};
  std::vector<std::uint8_t> map{kCellObstacle, kCellObstacle, kCellFree, kCellUnknown, kCellUnknown};
  overlay(observed, map);
  EXPECT_EQ(map, (std::vector<std::uint8_t>{kCellObstacle, kCellFree, kCellObstacle, kCellAgent, kCellUnknown}));
  const std::vector<float> p{0.01F, 0.99F, 0.01F, 0.5F, 0.99F};
  EXPECT_EQ(synthesize(observed, p, Thresholds{0.9, 0.9}),
            (std::vector<std::uint8_t>{kCellFree, kCellFree, kCellObstacle, kCellAgent, kCellObstacle}));
  std::vector<std::uint8_t> wrong(4);
  EXPECT_THROW(overlay(observed, wrong), std::invalid_argument);
}

// A 4 x 2 building (cells in row-major order 0..7):   S . . #
//                                                     . . # #
// observed: cell 0 (free) and cell 3 (obstacle). Predictions with delta_free 0.93 (free if p <= 0.035) and
// delta_obstacle 0.95 (obstacle if p >= 0.975):
//   cell 1 p 0.01 -> free (right)     cell 2 p 0.90 -> unknown (truth free)   cell 4 p 0.99 -> obstacle (wrong)
//   cell 5 p 0.02 -> free (right)     cell 6 p 0.50 -> unknown (truth wall)   cell 7 p 0.98 -> obstacle (right)
TEST(Metrics, PrecisionRecallF1DecidedAndAccuracyMatchAHandCount) {
  const Map truth = testing::map_from_ascii({"S..#", "..##"});
  const std::vector<std::uint8_t> observed{kCellFree,    kCellUnknown, kCellUnknown, kCellObstacle,
                                           kCellUnknown, kCellUnknown, kCellUnknown, kCellUnknown};
  const std::vector<float> p{0.5F, 0.01F, 0.90F, 0.5F, 0.99F, 0.02F, 0.50F, 0.98F};
  const auto synthesized = synthesize(observed, p, Thresholds{.delta_free = 0.93, .delta_obstacle = 0.95});
  EXPECT_EQ(synthesized, (std::vector<std::uint8_t>{kCellFree, kCellFree, kCellUnknown, kCellObstacle, kCellObstacle,
                                                    kCellFree, kCellUnknown, kCellObstacle}));
  PredictionCounts counts;
  counts.add(truth, observed, synthesized);
  EXPECT_EQ(counts.building_cells, 8);
  EXPECT_EQ(counts.observed_cells, 2);
  EXPECT_DOUBLE_EQ(counts.observed_fraction(), 0.25);
  // Synthesised map: truth free {0, 1, 2, 4, 5}: decided free {0, 1, 5}, obstacle {4}, unknown {2};
  //                  truth wall {3, 6, 7}: decided obstacle {3, 7}, unknown {6}.
  const Scores s = score(counts.synthesized);
  EXPECT_DOUBLE_EQ(s.free.precision, 1.0);  // 3 / 3
  EXPECT_DOUBLE_EQ(s.free.recall, 0.6);     // 3 / 5
  EXPECT_DOUBLE_EQ(s.free.f1, 0.75);        // 2 * 1 * 0.6 / 1.6
  EXPECT_DOUBLE_EQ(s.obstacle.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.obstacle.recall, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.obstacle.f1, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.min_f1(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.decided, 0.75);        // 6 / 8
  EXPECT_DOUBLE_EQ(s.accuracy, 5.0 / 6.0);  // 0, 1, 5, 3, 7 right of 6 decided
  // Over the decided cells only, the undecided 2 and 6 drop out of the recalls.
  EXPECT_DOUBLE_EQ(s.free.recall_decided, 0.75);  // 3 of the decided free cells {0, 1, 4, 5}
  EXPECT_DOUBLE_EQ(s.free.f1_decided, 6.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.obstacle.recall_decided, 1.0);  // 2 of the decided walls {3, 7}
  EXPECT_DOUBLE_EQ(s.obstacle.f1_decided, 0.8);      // 2 * (2/3) * 1 / (5/3)
  EXPECT_DOUBLE_EQ(s.min_f1_decided(), 0.8);
  // Unobserved cells {1, 2, 4, 5, 6, 7}: free {1, 5} right, {4} called a wall, {2} undecided; wall {7} right, {6}
  // undecided.
  const Scores u = score(counts.unobserved);
  EXPECT_DOUBLE_EQ(u.free.precision, 1.0);
  EXPECT_DOUBLE_EQ(u.free.recall, 0.5);
  EXPECT_DOUBLE_EQ(u.free.f1, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(u.obstacle.precision, 0.5);
  EXPECT_DOUBLE_EQ(u.obstacle.recall, 0.5);
  EXPECT_DOUBLE_EQ(u.obstacle.f1, 0.5);
  EXPECT_DOUBLE_EQ(u.decided, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(u.free.recall_decided, 2.0 / 3.0);  // {1, 5} of {1, 4, 5}
  EXPECT_DOUBLE_EQ(u.free.f1_decided, 0.8);
  EXPECT_DOUBLE_EQ(u.obstacle.recall_decided, 1.0);  // {7} of {7}
  EXPECT_DOUBLE_EQ(u.obstacle.f1_decided, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(u.min_f1_decided(), 2.0 / 3.0);
  // Pooling two maps doubles the counts and keeps the scores.
  PredictionCounts twice = counts;
  twice += counts;
  EXPECT_EQ(twice.maps, 2);
  EXPECT_DOUBLE_EQ(score(twice.synthesized).obstacle.f1, s.obstacle.f1);
  // Cells outside the building are not counted.
  const Map ringed = testing::map_from_ascii({" S.", " .#"});
  PredictionCounts r;
  r.add(ringed, std::vector<std::uint8_t>(6, kCellUnknown), std::vector<std::uint8_t>(6, kCellFree));
  EXPECT_EQ(r.building_cells, 4);
  EXPECT_DOUBLE_EQ(score(r.synthesized).free.precision, 0.75);
  EXPECT_THROW(r.add(ringed, std::vector<std::uint8_t>(5, kCellUnknown), std::vector<std::uint8_t>(6, kCellFree)),
               std::invalid_argument);
}

TEST(Metrics, NothingDecidedGivesZeroScoresNotNaN) {
  Confusion c{};
  c[0][2] = 4;
  c[1][2] = 1;
  const Scores s = score(c);
  EXPECT_EQ(s.free.f1, 0.0);
  EXPECT_EQ(s.free.f1_decided, 0.0);
  EXPECT_EQ(s.obstacle.recall_decided, 0.0);
  EXPECT_EQ(s.obstacle.precision, 0.0);
  EXPECT_EQ(s.decided, 0.0);
  EXPECT_EQ(s.accuracy, 0.0);
}

TEST(TuneThresholds, PicksTheSmallestDeltaPerClassThatReachesTheTargetPrecision) {
  // Ten unobserved cells: 8 free, 2 walls. Free cells p 0.01 (x7) and 0.25; walls 0.25 and 0.99.
  const Map truth = testing::map_from_ascii({"S.........", "########.."});
  std::vector<float> p(20, 0.5F);
  std::vector<std::uint8_t> observed(20, kCellUnknown);  // row 1 is observed, row 0 is not
  for (std::size_t i = 10; i < 20; ++i) observed[i] = truth.obstacle[i] != 0 ? kCellObstacle : kCellFree;
  for (int i = 0; i < 7; ++i) p[static_cast<std::size_t>(i)] = 0.01F;
  p[7] = 0.25F;
  // Row 0 has 10 free cells; make two of them walls in the truth.
  Map t = truth;
  t.obstacle[8] = 1;
  t.obstacle[9] = 1;
  p[8] = 0.25F;
  p[9] = 0.99F;
  const std::vector<Sample> samples{
      Sample{.map = 0, .exposure = 0.5F, .explorer = Explorer::kFrontier, .observed = observed}};
  const std::vector<Map> maps{t};
  const TuneResult r = tune_thresholds(maps, samples, {p}, {.target_precision = 0.95, .grid = {0.0, 0.4, 0.9}});
  // delta 0 and 0.4 decide both 0.25 cells as free (8 of 9 right: 0.889); delta 0.9 (p <= 0.05) 7 of 7.
  EXPECT_EQ(r.thresholds.delta_free, 0.9);
  EXPECT_EQ(r.thresholds.delta_obstacle, 0.0);  // p >= 0.5: only the 0.99 wall, right
  EXPECT_TRUE(r.met);
  EXPECT_EQ(r.table.at("free").at(0).at("decided_unobserved"), 9);
  const TuneResult strict = tune_thresholds(maps, samples, {p}, {.target_precision = 0.95, .grid = {0.0, 0.4}});
  EXPECT_FALSE(strict.met);  // no delta reaches 0.95 for free: the most precise (the first at 0.889) is taken
  EXPECT_EQ(strict.thresholds.delta_free, 0.0);
  EXPECT_THROW((void)tune_thresholds(maps, samples, {p}, {.target_precision = 0.95, .grid = {}}),
               std::invalid_argument);
  EXPECT_THROW((void)tune_thresholds(maps, samples, {p}, {.target_precision = 1.5}), std::invalid_argument);
}

TEST(Predictor, LoadsItsDeltasPredictsAndSynthesizesAndRefusesAnUntunedCheckpoint) {
  testing::TempDir dir;
  models::MapPredictor net({.channels = {4, 4}, .strides = {2, 2}, .height = 8, .width = 8});
  net.initialize(3);
  const auto untuned = dir.file("untuned.safetensors");
  models::save_model(untuned, net, nullptr);
  try {
    (void)Predictor::load(untuned);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("untuned.safetensors"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("delta_free"), std::string::npos) << e.what();
  }
  nn::Metadata m;
  write_thresholds(Thresholds{0.2, 0.3}, m);
  const auto tuned = dir.file("tuned.safetensors");
  models::save_model(tuned, net, nullptr, m);
  Predictor p = Predictor::load(tuned);
  EXPECT_EQ(p.thresholds().delta_free, 0.2);
  EXPECT_EQ(p.thresholds().delta_obstacle, 0.3);
  // A 5 x 3 observation (not a multiple of the stride: padded inside, cropped on the way out).
  std::vector<std::uint8_t> cells(15, kCellUnknown);
  cells[0] = kCellFree;
  cells[7] = kCellObstacle;
  const auto prob = p.predict(cells, 5, 3);
  ASSERT_EQ(prob.size(), 15U);
  const auto syn = p.synthesize(cells, 5, 3);
  EXPECT_EQ(syn, synthesize(cells, prob, p.thresholds()));
  EXPECT_EQ(syn[0], kCellFree);
  EXPECT_EQ(syn[7], kCellObstacle);
  EXPECT_THROW(p.set_thresholds(Thresholds{-1.0, 0.5}), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::predict
