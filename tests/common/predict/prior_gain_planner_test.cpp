// frontier+prior (common/predict/prior_gain_planner.hpp): the frontier planner on the observed map whose rays
// stop at predicted obstacles, with fake predictors whose output is known.
#include "common/predict/prior_gain_planner.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

#include "common/maps/generate.hpp"
#include "common/planning/episode.hpp"
#include "common/predict/probability_source.hpp"

namespace surveyor::predict {
namespace {

using Cells = std::vector<std::uint8_t>;

sim::EnvConfig env_config(double target) {
  sim::EnvConfig c;
  c.target_exposure = target;
  return c;
}

Map d1_map(std::uint64_t seed) { return maps::generate_map_set(maps::MapKind::kD1, 1, seed).maps.front(); }

// A predictor that knows the truth: every unknown building cell gets its true class.
SynthesizedView::Synthesizer oracle(const Map& truth) {
  return [&truth](std::span<const std::uint8_t> cells, int, int) -> std::optional<Cells> {
    Cells out(cells.begin(), cells.end());
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (out[i] == sim::kUnknownValue && truth.building[i] != 0)
        out[i] = truth.obstacle[i] != 0 ? sim::kObstacleValue : sim::kFreeValue;
    }
    return out;
  };
}

TEST(PriorGainPlanner, WithoutPredictedObstaclesItPlansAsTheFrontierPlanner) {
  const Map map = d1_map(100);
  planning::FrontierPlanner plain({});
  const planning::EpisodeRecord base = planning::run_episode(plain, map, env_config(0.98));
  // A predictor that decides every unknown cell free: nothing blocks a ray that would not be blocked anyway.
  PriorGainPlanner all_free(
      [](std::span<const std::uint8_t> cells, int, int) -> std::optional<Cells> {
        Cells out(cells.begin(), cells.end());
        for (auto& c : out) c = c == sim::kUnknownValue ? sim::kFreeValue : c;
        return out;
      },
      {}, 1, "all free");
  const planning::EpisodeRecord rec = planning::run_episode(all_free, map, env_config(0.98));
  EXPECT_EQ(rec.path, base.path);
  EXPECT_EQ(rec.steps, base.steps);
  // No answer at all: every step is planned without blockers, and counted.
  auto use = std::make_shared<PredictionUse>();
  PriorGainPlanner silent([](std::span<const std::uint8_t>, int, int) -> std::optional<Cells> { return std::nullopt; },
                          {}, 1, "silent", use);
  const planning::EpisodeRecord unanswered = planning::run_episode(silent, map, env_config(0.98));
  EXPECT_EQ(unanswered.path, base.path);
  EXPECT_EQ(silent.unpredicted_moves(), unanswered.steps);
  EXPECT_EQ(use->counts().moves, unanswered.steps);
  EXPECT_EQ(use->counts().unpredicted_moves, unanswered.steps);
}

// With the truth as its prediction the blockers are the unknown walls, the episode is judged on the observed
// map alone (no exposure with prediction), and the planner's paths stay on observed free cells.
TEST(PriorGainPlanner, BlocksAtPredictedObstaclesAndCountsOnlyWhatIsObserved) {
  const Map map = d1_map(101);
  PriorGainPlanner planner(oracle(map), {}, 1, "oracle");
  sim::MappingEnv env(env_config(0.98));
  env.reset(map);
  planner.reset();
  ASSERT_TRUE(planner.act({env.knowledge(), env.agent(), env.rays()}).has_value());
  const std::span<const std::uint8_t> blockers = planner.blockers();
  ASSERT_EQ(blockers.size(), map.obstacle.size());
  int blocked = 0;
  for (std::size_t i = 0; i < blockers.size(); ++i) {
    const bool unknown_wall =
        env.knowledge().values()[i] == sim::kUnknownValue && map.building[i] != 0 && map.obstacle[i] != 0;
    ASSERT_EQ(blockers[i] != 0, unknown_wall) << "cell " << i;
    blocked += unknown_wall ? 1 : 0;
  }
  EXPECT_GT(blocked, 0);

  const planning::EpisodeRecord rec = planning::run_episode(planner, map, env_config(0.98));
  EXPECT_TRUE(rec.success);
  EXPECT_EQ(rec.collisions, 0);
  EXPECT_FALSE(rec.prediction);
  EXPECT_DOUBLE_EQ(rec.final_observed_exposure, rec.final_exposure);
  EXPECT_GE(rec.final_exposure, 0.98);
  EXPECT_DOUBLE_EQ(rec.map_score.accuracy(), 1.0);  // the final map is the observation
}

TEST(PriorGainPlanner, RejectsAMissingSourceOrCadence) {
  EXPECT_THROW(PriorGainPlanner(std::shared_ptr<ProbabilitySource>{}, Thresholds{}, {}, 1, "none"),
               std::invalid_argument);
  EXPECT_THROW(PriorGainPlanner(SynthesizedView::Synthesizer{}, {}, 1, "none"), std::invalid_argument);
  try {
    const PriorGainPlanner planner(
        [](std::span<const std::uint8_t>, int, int) -> std::optional<Cells> { return std::nullopt; }, {}, 0, "x");
    FAIL() << "predict_every_cells 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frontier+prior: predict_every_cells 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace surveyor::predict
