// The predictor trainer's per-cell loss: which cells each loss_cells mode counts and their weights, by hand.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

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

}  // namespace
}  // namespace surveyor::learner
