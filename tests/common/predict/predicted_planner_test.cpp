// frontier+pred (common/predict/predicted_planner.hpp) and the episode's exposure with prediction and map
// score (common/planning/episode.hpp), on hand-made maps with fake predictors whose output is known.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "common/models/map_predictor.hpp"
#include "common/planning/episode.hpp"
#include "common/predict/predicted_planner.hpp"
#include "common/predict/predictor.hpp"
#include "common/predict/probability_source.hpp"
#include "common/sim/mapping_env.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::predict {
namespace {

using planning::run_episode;
using sim::kFreeValue;
using sim::kObstacleValue;
using sim::kUnknownValue;
using Cells = std::vector<std::uint8_t>;

// A corridor of 10 building cells, x = 1..10 on row 1; the start at x = 1.
Map corridor() { return testing::map_from_ascii({"            ", " S......... ", "            "}, "corridor"); }

sim::EnvConfig env_config(int range, int rays, double target, int max_steps) {
  sim::EnvConfig c;
  c.sensor.range = range;
  c.sensor.num_rays = rays;
  c.target_exposure = target;
  c.max_steps = max_steps;
  return c;
}

// Fake predictor: every unknown cell in an even column is free.
Cells even_columns_free(std::span<const std::uint8_t> cells, int width, int /*height*/) {
  Cells out(cells.begin(), cells.end());
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i] == kUnknownValue && (static_cast<int>(i) % width) % 2 == 0) out[i] = kFreeValue;
  }
  return out;
}

bool next_to_observed_free(std::span<const std::uint8_t> cells, int width, int height, int i, int reach) {
  const int x = i % width;
  const int y = i / width;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int nx = x + dx;
      const int ny = y + dy;
      if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
      if (cells[static_cast<std::size_t>(ny * width + nx)] == kFreeValue) return true;
    }
  }
  return false;
}

TEST(ExposureWithPrediction, CountsObservedPlusDecidedBuildingCellsOfTheCurrentStep) {
  const Map map = corridor();
  // Range 1: the agent sees its two corridor neighbours. Reset at x = 1: observed {1, 2}, predicted free
  // {4, 6, 8, 10} -> 6 / 10. Then x = 2: observed {1..3} + {4, 6, 8, 10} = 7; x = 3: {1..4} + {6, 8, 10} = 7;
  // x = 4: {1..5} + {6, 8, 10} = 8 >= 0.75: success after 3 steps with 5 cells observed.
  PredictedPlanner planner(even_columns_free, {}, "even-columns");
  const auto rec = run_episode(planner, map, env_config(1, 16, 0.75, 50));
  EXPECT_TRUE(rec.prediction);
  EXPECT_TRUE(rec.success);
  EXPECT_EQ(rec.steps, 3);
  ASSERT_EQ(rec.exposure_curve.size(), 4U);
  EXPECT_FLOAT_EQ(rec.exposure_curve[0], 0.6F);
  EXPECT_FLOAT_EQ(rec.exposure_curve[1], 0.7F);
  EXPECT_FLOAT_EQ(rec.exposure_curve[2], 0.7F);
  EXPECT_FLOAT_EQ(rec.exposure_curve[3], 0.8F);
  EXPECT_DOUBLE_EQ(rec.final_exposure, 0.8);
  EXPECT_DOUBLE_EQ(rec.final_observed_exposure, 0.5);
  EXPECT_EQ(rec.collisions, 0);
  // The final map: 8 decided cells, all truly free.
  EXPECT_EQ(rec.map_score.building_cells, 10);
  EXPECT_EQ(rec.map_score.decided, 8);
  EXPECT_EQ(rec.map_score.correct, 8);
  // One predictor run per knowledge state (reset + 3 steps that each revealed a cell).
  EXPECT_EQ(rec.predictions, 4);
  // Without prediction the same target needs 6 steps (observed {1..8} at x = 7) on the same map.
  planning::FrontierPlanner plain({});
  const auto base = run_episode(plain, map, env_config(1, 16, 0.75, 50));
  EXPECT_FALSE(base.prediction);
  EXPECT_EQ(base.steps, 6);
  EXPECT_DOUBLE_EQ(base.final_exposure, base.final_observed_exposure);
}

TEST(ExposureWithPrediction, PredictingEveryFewCellsKeepsTheLastPredictionUnderTheNewObservation) {
  const Map map = corridor();
  int calls = 0;
  PredictedPlannerConfig config;
  config.predict_every_cells = 2;
  PredictedPlanner planner(
      [&calls](std::span<const std::uint8_t> cells, int w, int h) {
        ++calls;
        return even_columns_free(cells, w, h);
      },
      config, "even-columns");
  const auto rec = run_episode(planner, map, env_config(1, 16, 1.0, 4));
  // Each step reveals one cell: the predictor runs at reset, after step 2 and after step 4.
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(rec.predictions, 3);
  // The curve is the same as with a prediction every step, because this predictor's output on the cells
  // still unknown does not depend on the observation.
  ASSERT_EQ(rec.exposure_curve.size(), 5U);
  EXPECT_FLOAT_EQ(rec.exposure_curve[0], 0.6F);
  EXPECT_FLOAT_EQ(rec.exposure_curve[1], 0.7F);
  EXPECT_FLOAT_EQ(rec.exposure_curve[4], 0.8F);
  EXPECT_THROW(PredictedPlanner(even_columns_free, PredictedPlannerConfig{{}, 0}, "x"), std::invalid_argument);
}

TEST(ExposureWithPrediction, StepsWithoutAnAnswerPlanOnTheObservationAndAreCounted) {
  const Map map = corridor();
  // A source that has no answer for its 2nd and 3rd calls (a service that is down for a while).
  int calls = 0;
  auto use = std::make_shared<PredictionUse>();
  PredictedPlanner planner(
      [&calls](std::span<const std::uint8_t> cells, int w, int h) -> std::optional<Cells> {
        ++calls;
        if (calls == 2 || calls == 3) return std::nullopt;
        return even_columns_free(cells, w, h);
      },
      {}, "flaky", use);
  const auto rec = run_episode(planner, map, env_config(1, 16, 0.75, 50));
  // Reset at x = 1: predicted, 6 / 10. x = 2: no answer, observed only 3 / 10; x = 3: no answer, 4 / 10;
  // x = 4: asked again (the observation changed) and answered: {1..5} + {6, 8, 10} = 8 / 10.
  ASSERT_EQ(rec.exposure_curve.size(), 4U);
  EXPECT_FLOAT_EQ(rec.exposure_curve[0], 0.6F);
  EXPECT_FLOAT_EQ(rec.exposure_curve[1], 0.3F);
  EXPECT_FLOAT_EQ(rec.exposure_curve[2], 0.4F);
  EXPECT_FLOAT_EQ(rec.exposure_curve[3], 0.8F);
  EXPECT_TRUE(rec.success);
  EXPECT_EQ(calls, 4);
  EXPECT_EQ(rec.predictions, 2);  // answered runs only
  // Moves 2 and 3 were planned on the observation alone (after the unanswered states).
  EXPECT_EQ(planner.unpredicted_moves(), 2);
  const PredictionUseCounts c = use->counts();
  EXPECT_EQ(c.moves, 3);
  EXPECT_EQ(c.unpredicted_moves, 2);
}

TEST(ProbabilitySource, TheLocalSourceThresholdedIsThePredictorsSynthesis) {
  const Map map = testing::map_from_ascii({"S.....#.", "..#.....", "....#...", "........"}, "small");
  auto net = std::make_unique<models::MapPredictor>(
      models::MapPredictorConfig{.channels = {4, 4}, .strides = {2, 2}, .height = 4, .width = 8});
  net->initialize(7);
  auto predictor = std::make_shared<Predictor>(std::move(net), Thresholds{0.2, 0.3});
  sim::MappingEnv env(env_config(2, 16, 1.0, 10));
  env.reset(map);
  const auto& k = env.knowledge();
  const std::span<const std::uint8_t> cells{k.values(), static_cast<std::size_t>(k.width() * k.height())};
  LocalProbabilitySource source(predictor);
  const auto p = source.probabilities(cells, k.width(), k.height());
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(synthesize(cells, *p, predictor->thresholds()), predictor->synthesize(k));
  EXPECT_THROW(LocalProbabilitySource(nullptr), std::invalid_argument);
  // The planner over a source: the same walk as over the Predictor itself.
  PredictedPlanner a(std::make_shared<LocalProbabilitySource>(predictor), predictor->thresholds(), {}, "a");
  PredictedPlanner b(predictor, {}, "b");
  const auto ra = run_episode(a, map, env_config(2, 16, 0.9, 40));
  const auto rb = run_episode(b, map, env_config(2, 16, 0.9, 40));
  EXPECT_EQ(ra.path, rb.path);
  EXPECT_EQ(ra.exposure_curve, rb.exposure_curve);
  EXPECT_THROW(PredictedPlanner(std::make_shared<LocalProbabilitySource>(predictor), Thresholds{2.0, 0.5}, {}, "bad"),
               std::invalid_argument);
}

TEST(MapScore, AccuracyOverBuildingCellsByHand) {
  // Truth (row-major): free, free, wall / wall, free, free; a third row outside the building.
  const Map truth = testing::map_from_ascii({"S.#", "#..", "   "});
  // Decided: free (right), obstacle (wrong), obstacle (right) / free (wrong), unknown, free (right);
  // the outside row says free, which would be wrong, but is not counted.
  const Cells cells{kFreeValue, kObstacleValue, kObstacleValue, kFreeValue, kUnknownValue,
                    kFreeValue, kFreeValue,     kFreeValue,     kFreeValue};
  const planning::MapScore s = planning::score_map(truth, cells);
  EXPECT_EQ(s.building_cells, 6);
  EXPECT_EQ(s.decided, 5);
  EXPECT_EQ(s.correct, 3);
  EXPECT_DOUBLE_EQ(s.accuracy(), 0.6);
  EXPECT_EQ(s.free_decided, 3);
  EXPECT_EQ(s.free_correct, 2);
  EXPECT_DOUBLE_EQ(s.free_accuracy(), 2.0 / 3.0);
  EXPECT_EQ(s.obstacle_decided, 2);
  EXPECT_EQ(s.obstacle_correct, 1);
  EXPECT_DOUBLE_EQ(s.obstacle_accuracy(), 0.5);
  EXPECT_DOUBLE_EQ(planning::decided_fraction(truth, cells), 5.0 / 6.0);
  EXPECT_THROW((void)planning::score_map(truth, Cells(4, kFreeValue)), std::invalid_argument);
}

TEST(PredictedPlanner, AFalseWallAtTheFrontierHandsOverToThePlainPlannerAndTheMapShowsTheError) {
  const Map map = corridor();
  // Fake predictor: every unknown cell next to an observed free cell is a wall (it closes the corridor).
  const auto walls = [](std::span<const std::uint8_t> cells, int w, int h) {
    Cells out(cells.begin(), cells.end());
    for (int i = 0; i < w * h; ++i) {
      if (cells[static_cast<std::size_t>(i)] == kUnknownValue && next_to_observed_free(cells, w, h, i, 1))
        out[static_cast<std::size_t>(i)] = kObstacleValue;
    }
    return out;
  };
  PredictedPlanner planner(walls, {}, "walls");
  const auto rec = run_episode(planner, map, env_config(1, 16, 1.0, 50));
  // Reset: observed {1, 2} + wall {3}: 3 / 10. The synthesised map has no reachable frontier, so every move
  // is the fallback's; at x = 8 the observation {1..9} and the false wall at 10 decide every cell.
  EXPECT_FLOAT_EQ(rec.exposure_curve.front(), 0.3F);
  EXPECT_TRUE(rec.success);
  EXPECT_EQ(rec.steps, 7);
  EXPECT_EQ(rec.fallback_moves, 7);
  EXPECT_FALSE(rec.gave_up);
  EXPECT_EQ(rec.collisions, 0);
  EXPECT_DOUBLE_EQ(rec.final_observed_exposure, 0.9);
  EXPECT_EQ(rec.map_score.decided, 10);
  EXPECT_EQ(rec.map_score.correct, 9);  // the false wall at x = 10
  EXPECT_EQ(rec.map_score.obstacle_decided, 1);
  EXPECT_EQ(rec.map_score.obstacle_correct, 0);
}

// Rooms and doors: 14 x 9 with two inside walls.
Map rooms() {
  return testing::map_from_ascii({"                ", " S....#........ ", " .....#........ ", " ..........#... ",
                                  " .....#....#... ", " ######....#... ", " .....#....#... ", " ..........#... ",
                                  " .....#........ ", " .....#######.. ", "                "},
                                 "rooms");
}

// An open room with pillars on the diagonal from the start: the short way to the far corner cuts through
// them, so a planner that trusted "free" predictions of unobserved diagonal cells would walk into one.
Map pillars() {
  return testing::map_from_ascii(
      {"            ", " S......... ", " .......... ", " ..#....... ", " ...#...... ", " ....#..... ", " .....#.... ",
       " ......#... ", " .......... ", " .......... ", "            "},
      "pillars");
}

TEST(PredictedPlanner, NeverCollidesWhenItsPredictorCallsEveryNearbyWallFree) {
  for (const Map& map : {rooms(), pillars()}) {
    // The worst predictor for safety: every unknown cell within 2 of an observed free cell is free (walls
    // too); farther cells stay unknown so there is something left to explore.
    const auto optimistic = [](std::span<const std::uint8_t> cells, int w, int h) {
      Cells out(cells.begin(), cells.end());
      for (int i = 0; i < w * h; ++i) {
        if (cells[static_cast<std::size_t>(i)] == kUnknownValue && next_to_observed_free(cells, w, h, i, 2))
          out[static_cast<std::size_t>(i)] = kFreeValue;
      }
      return out;
    };
    // The paper's 16-ray sensor sees all 8 neighbours every step; 4 axis rays leave the diagonal neighbours
    // unobserved, so there the planner must not trust the prediction next to the agent.
    for (const int rays : {16, 4}) {
      PredictedPlanner planner(optimistic, {}, "optimistic");
      const auto rec = run_episode(planner, map, env_config(rays == 16 ? 3 : 6, rays, 1.0, 400));
      EXPECT_EQ(rec.collisions, 0) << map.name << ", " << rays << " rays";
      EXPECT_GT(rec.steps, 5) << map.name << ", " << rays << " rays";
      if (rays == 4) {
        EXPECT_GT(planner.masked_neighbours(), 0) << map.name;
      } else {
        EXPECT_EQ(planner.masked_neighbours(), 0) << map.name;
      }
      // The walls it called free are wrong in the final map unless they were observed.
      EXPECT_LE(rec.map_score.correct, rec.map_score.decided);
    }
  }
}

TEST(PredictedPlanner, RunsWithARealPredictorAndCountsItsDecidedCells) {
  const Map map = rooms();
  auto net = std::make_unique<models::MapPredictor>(
      models::MapPredictorConfig{.channels = {4, 4}, .strides = {2, 2}, .height = 12, .width = 16});
  net->initialize(5);
  auto predictor = std::make_shared<Predictor>(std::move(net), Thresholds{0.0, 0.0});  // decides every cell
  // The same network, for the expected value of the first exposure.
  sim::MappingEnv env(env_config(3, 16, 1.0, 400));
  env.reset(map);
  const Cells first = predictor->synthesize(env.knowledge());
  const double expected = planning::decided_fraction(map, first);
  EXPECT_DOUBLE_EQ(expected, 1.0);  // delta 0: every cell decided, so the target is met at reset
  PredictedPlanner planner(predictor, {}, "tiny");
  EXPECT_NE(planner.name().find("tiny"), std::string::npos);
  auto rec = run_episode(planner, map, env_config(3, 16, 1.0, 400));
  EXPECT_TRUE(rec.success);
  EXPECT_EQ(rec.steps, 0);
  EXPECT_EQ(rec.predictions, 1);
  EXPECT_EQ(planning::score_map(map, first).correct, rec.map_score.correct);
  // With delta 1 only certain cells are decided: it explores like the plain planner, safely.
  predictor->set_thresholds(Thresholds{1.0, 1.0});
  rec = run_episode(planner, map, env_config(3, 16, 0.9, 400));
  EXPECT_TRUE(rec.success);
  EXPECT_GT(rec.steps, 0);
  EXPECT_EQ(rec.collisions, 0);
  EXPECT_GE(rec.predictions, 2);
}

}  // namespace
}  // namespace surveyor::predict
