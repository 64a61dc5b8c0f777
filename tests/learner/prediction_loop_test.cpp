// ppo+pred, the paper's model-based mode: the training envs plan and show the synthesised map
// (rl::VecEnvConfig::prediction), their episodes end and are rewarded on the exposure with prediction, a
// restore replays them, and the evaluation planner (predict::PredictedPlanner around the policy) sees
// exactly what the training envs showed. Fake predictors with known output keep the tests exact.
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/grid/moves.hpp"
#include "common/maps/generate.hpp"
#include "common/planning/episode.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/predict/predicted_planner.hpp"
#include "common/predict/prior_gain_planner.hpp"
#include "common/predict/synthesized_view.hpp"
#include "learner/checkpoint.hpp"
#include "learner/policy_planner.hpp"
#include "learner/ppo_config.hpp"
#include "tests/learner/ppo_test_support.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::learner {
namespace {

using Cells = std::vector<std::uint8_t>;

// An oracle "predictor" of one map: every unknown building cell within `reach` cells of an observed free
// cell gets its true value. Decides a lot early, as a good predictor does, and is never wrong.
predict::SynthesizedView::Synthesizer near_truth(const Map& truth, int reach) {
  return [&truth, reach](std::span<const std::uint8_t> cells, int width, int height) -> std::optional<Cells> {
    Cells out(cells.begin(), cells.end());
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const auto i = static_cast<std::size_t>(y * width + x);
        if (cells[i] != sim::kUnknownValue || truth.building[i] == 0) continue;
        bool near = false;
        for (int dy = -reach; dy <= reach && !near; ++dy) {
          for (int dx = -reach; dx <= reach && !near; ++dx) {
            const int nx = x + dx;
            const int ny = y + dy;
            near = nx >= 0 && ny >= 0 && nx < width && ny < height &&
                   cells[static_cast<std::size_t>(ny * width + nx)] == sim::kFreeValue;
          }
        }
        if (near) out[i] = truth.obstacle[i] != 0 ? sim::kObstacleValue : sim::kFreeValue;
      }
    }
    return out;
  };
}

PpoConfig pred_config(int max_moves, double target) {
  PpoConfig c = testing::small_ppo_config(2, 8, 3);
  c.frontier_prior = 5.0F;
  c.goal_max_moves = max_moves;
  c.target_exposure = target;
  return c;
}

rl::VecEnvConfig with_oracle(const PpoConfig& c, int num_envs, const Map& truth, int reach, int every = 1) {
  rl::VecEnvConfig v = vec_env_config(c, num_envs, 7);
  v.prediction = [&truth, reach, every] {
    return std::make_unique<predict::SynthesizedView>(near_truth(truth, reach), every);
  };
  return v;
}

Map d1_map() { return maps::generate_map_set(maps::MapKind::kD1, 1, 100).maps[0]; }

// The training env of `v` on `map` alone, from the map's start, always taking action 0 ("follow the planner"),
// moves through `episode` (a planner's on the same map): the same length, success, final exposure and path.
void expect_action_zero_walks(const rl::VecEnvConfig& v, const Map& map, const planning::EpisodeRecord& episode) {
  const std::vector<Map> maps{map};
  rl::VecEnv envs(v, maps);
  std::vector<int> actions{0};
  std::vector<float> rewards(1), dones(1);
  std::vector<rl::EpisodeStats> finished;
  std::vector<std::uint8_t> moves;
  while (finished.empty()) {
    envs.step(actions, rewards, dones, finished);
    if (dones[0] == 0.0F) moves = envs.snapshot().envs[0].actions;
  }
  EXPECT_EQ(finished[0].length, episode.steps);
  EXPECT_TRUE(finished[0].success);
  EXPECT_FLOAT_EQ(finished[0].final_exposure, static_cast<float>(episode.final_exposure));
  std::vector<Cell> path{map.start};
  for (const std::uint8_t m : moves) path.push_back(move_target(path.back(), m));
  ASSERT_LE(path.size(), episode.path.size());
  EXPECT_TRUE(std::equal(path.begin(), path.end(), episode.path.begin()));
}

// Untrained, greedy and with the prior, a goal policy is the frontier planner re-planning every move (the
// goal-actions test); on the synthesised map the same holds for ppo+pred against frontier+pred, and the
// training env, always taking action 0 from the map's start, moves through the same episode.
TEST(PredictionInTheLoop, UntrainedPpoPredPlansAsFrontierPredAndTheTrainingEnvAgrees) {
  const Map map = d1_map();
  const PpoConfig c = pred_config(16, 0.95);
  sim::EnvConfig env;
  env.target_exposure = c.target_exposure;
  predict::PredictedPlanner ppo_pred(near_truth(map, 3), {}, "oracle", {},
                                     std::make_unique<PolicyPlanner>(make_policy(c, 1), PolicyPlannerOptions{}));
  predict::PredictedPlanner frontier_pred(near_truth(map, 3), {}, "oracle", {},
                                          std::make_unique<testing::ResetEveryMove>());
  const planning::EpisodeRecord a = planning::run_episode(ppo_pred, map, env);
  const planning::EpisodeRecord b = planning::run_episode(frontier_pred, map, env);
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.path, b.path);
  EXPECT_TRUE(a.prediction);
  EXPECT_LT(a.final_observed_exposure, c.target_exposure);  // the prediction ended it early
  EXPECT_EQ(a.collisions, 0);
  EXPECT_EQ(ppo_pred.name().rfind("ppo+pred(ppo (greedy)", 0), 0U) << ppo_pred.name();
  EXPECT_EQ(frontier_pred.name().rfind("frontier+pred(", 0), 0U) << frontier_pred.name();

  rl::VecEnvConfig v = with_oracle(c, 1, map, 3);
  v.random_start = false;
  expect_action_zero_walks(v, map, a);
}

// predictor_use prior (frontier+prior's use of the predictor): the untrained greedy goal policy with the
// prior, wrapped as the evaluation wraps it (predict::PriorGainPlanner), plans as frontier+prior does, on the
// observed map, and the training env with prediction_as_prior moves through the same episode, judged on the
// observed exposure.
TEST(PredictionInTheLoop, AsAPriorUntrainedPpoPlansAsFrontierPriorAndTheTrainingEnvAgrees) {
  const Map map = d1_map();
  PpoConfig c = pred_config(16, 0.95);
  c.predictor = "oracle";
  c.predictor_use = "prior";
  EXPECT_EQ(testing::validation_message(c), "accepted");
  sim::EnvConfig env;
  env.target_exposure = c.target_exposure;
  predict::PriorGainPlanner ppo_prior(near_truth(map, 3), {}, 1, "oracle", {},
                                      std::make_unique<PolicyPlanner>(make_policy(c, 1), PolicyPlannerOptions{}));
  predict::PriorGainPlanner frontier_prior(near_truth(map, 3), {}, 1, "oracle", {},
                                           std::make_unique<testing::ResetEveryMove>());
  testing::ResetEveryMove frontier;
  const planning::EpisodeRecord a = planning::run_episode(ppo_prior, map, env);
  const planning::EpisodeRecord b = planning::run_episode(frontier_prior, map, env);
  const planning::EpisodeRecord plain = planning::run_episode(frontier, map, env);
  ASSERT_TRUE(a.success);
  EXPECT_EQ(a.path, b.path);
  EXPECT_NE(a.path, plain.path);  // the blockers reached the policy's goal ranking
  EXPECT_FALSE(a.prediction);
  EXPECT_DOUBLE_EQ(a.final_exposure, a.final_observed_exposure);
  EXPECT_GT(a.predictions, 0);
  EXPECT_EQ(a.collisions, 0);
  EXPECT_EQ(ppo_prior.name().rfind("ppo+prior(ppo (greedy)", 0), 0U) << ppo_prior.name();

  rl::VecEnvConfig v = with_oracle(c, 1, map, 3);
  v.random_start = false;
  EXPECT_TRUE(v.prediction_as_prior);  // vec_env_config's reading of predictor_use
  expect_action_zero_walks(v, map, a);
}

// A decision's reward is the paper's reward per move, taken on the exposure with prediction: n_new is the
// building cells newly decided, E the decided fraction.
TEST(PredictionInTheLoop, RewardsAreThoseOfTheExposureWithPrediction) {
  const Map map = d1_map();
  const std::vector<Map> maps{map};
  const PpoConfig c = pred_config(6, 0.98);
  rl::VecEnv envs(with_oracle(c, 1, map, 2), maps);
  const rl::EnvSnapshot start = envs.snapshot().envs[0];
  std::vector<int> actions{2};
  std::vector<float> rewards(1), dones(1);
  std::vector<rl::EpisodeStats> finished;
  envs.step(actions, rewards, dones, finished);
  const std::vector<std::uint8_t> moves = envs.snapshot().envs[0].actions;
  ASSERT_GE(moves.size(), 2U);

  const rl::VecEnvConfig plain = vec_env_config(c, 1, 7);
  sim::MappingEnv env(plain.env);
  env.reset(map, Cell{start.start_cell % map.width, start.start_cell / map.width});
  predict::SynthesizedView view(near_truth(map, 2), 1);
  int decided = planning::score_map(map, view.synthesized(env.knowledge())).decided;
  float expected = 0.0F;
  float observed_only = 0.0F;
  for (const std::uint8_t m : moves) {
    const sim::StepResult r = env.step(m);
    observed_only += r.reward;
    const planning::MapScore s = planning::score_map(map, view.synthesized(env.knowledge()));
    expected += sim::step_reward(plain.env, r.collided, std::max(0, s.decided - decided),
                                 static_cast<double>(s.decided) / s.building_cells, s.building_cells);
    decided = s.decided;
  }
  EXPECT_FLOAT_EQ(rewards[0], expected);
  EXPECT_NE(rewards[0], observed_only);  // the prediction changed the reward
}

// Checkpoints restore envs by replaying their moves; with prediction every few cells the cached prediction
// depends on the episode's history, and the replay rebuilds it: the restored envs go on bit for bit.
TEST(PredictionInTheLoop, RestoreReplaysPredictedEpisodesExactly) {
  const Map map = d1_map();
  const std::vector<Map> maps{map};
  PpoConfig c = pred_config(5, 0.6);
  c.env_threads = 2;
  rl::VecEnv a(with_oracle(c, 3, map, 2, 5), maps);
  std::vector<int> actions(3);
  std::vector<float> ra(3), rb(3), da(3), db(3);
  std::vector<rl::EpisodeStats> fa, fb;
  for (int t = 0; t < 25; ++t) {
    for (int i = 0; i < 3; ++i) actions[static_cast<std::size_t>(i)] = (t * 5 + i * 3) % 8;
    a.step(actions, ra, da, fa);
  }
  EXPECT_FALSE(fa.empty());  // episodes ended (on the exposure with prediction) and began again
  for (const rl::EpisodeStats& e : fa) {
    if (e.success) {
      EXPECT_GE(e.final_exposure, 0.6F);
    }
  }
  c.env_threads = 1;
  rl::VecEnv b(with_oracle(c, 3, map, 2, 5), maps);
  b.restore(a.snapshot());
  EXPECT_TRUE(std::ranges::equal(a.observations(), b.observations()));
  for (int t = 25; t < 50; ++t) {
    for (int i = 0; i < 3; ++i) actions[static_cast<std::size_t>(i)] = (t * 3 + i) % 8;
    a.step(actions, ra, da, fa);
    b.step(actions, rb, db, fb);
    ASSERT_EQ(ra, rb) << "step " << t;
    ASSERT_EQ(da, db) << "step " << t;
    ASSERT_TRUE(std::ranges::equal(a.observations(), b.observations())) << "step " << t;
  }
}

TEST(PredictionInTheLoop, SettingsThatDoNotFitAreRefusedWithTheirNames) {
  PpoConfig c = pred_config(8, 0.98);
  c.predictor = "p.safetensors";
  EXPECT_EQ(testing::validation_message(c), "accepted");
  PpoConfig moves = c;
  moves.goal_max_moves = 0;
  EXPECT_NE(testing::validation_message(moves).find("'predictor' = p.safetensors needs goal actions"),
            std::string::npos)
      << testing::validation_message(moves);
  PpoConfig endgame = c;
  endgame.endgame_fraction = 0.2;
  EXPECT_NE(testing::validation_message(endgame).find("takes no end-game starts"), std::string::npos);
  PpoConfig bc = c;
  bc.bc_steps = 100;
  EXPECT_NE(testing::validation_message(bc).find("has no imitation warm start"), std::string::npos);
  PpoConfig delta = c;
  delta.predictor_delta_obstacle = 1.5;
  EXPECT_NE(testing::validation_message(delta).find("'predictor_delta_obstacle' = 1.5 is outside [0, 1]"),
            std::string::npos)
      << testing::validation_message(delta);
  PpoConfig free_delta = c;
  free_delta.predictor_delta_free = -0.5;
  EXPECT_NE(testing::validation_message(free_delta).find("'predictor_delta_free' = -0.5 is outside [0, 1]"),
            std::string::npos)
      << testing::validation_message(free_delta);
  PpoConfig every = c;
  every.predict_every_cells = 0;
  EXPECT_NE(testing::validation_message(every).find("'predict_every_cells' = 0 must be >= 1"), std::string::npos);
  PpoConfig use = c;
  use.predictor_use = "blockers";
  EXPECT_NE(testing::validation_message(use).find("'predictor_use' = blockers must be map or prior"), std::string::npos)
      << testing::validation_message(use);
  use.predictor_use = "prior";
  use.predictor.clear();
  EXPECT_NE(testing::validation_message(use).find("'predictor_use' = prior needs a predictor"), std::string::npos);

  const Map map = d1_map();
  const std::vector<Map> maps{map};
  // A predictor file that is not there is named when the envs are made.
  c.predictor = ::testing::TempDir() + "no_such_predictor.safetensors";
  EXPECT_NE(testing::error_of<std::runtime_error>([&] {
              rl::VecEnv envs(vec_env_config(c, 1, 1), maps);
            }).find("no_such_predictor.safetensors"),
            std::string::npos);
  // Prediction without goal actions.
  PpoConfig plain = pred_config(0, 0.98);
  plain.frontier_prior = 0.0F;
  rl::VecEnvConfig v = with_oracle(plain, 1, map, 2);
  EXPECT_NE(testing::error_of<std::invalid_argument>([&] { rl::VecEnv envs(v, maps); }).find("needs goal actions"),
            std::string::npos);
  // A factory that makes no view, and end-game starts with prediction, refused by the VecEnv itself.
  rl::VecEnvConfig no_view = vec_env_config(pred_config(8, 0.98), 1, 1);
  no_view.prediction = [] { return std::unique_ptr<predict::SynthesizedView>(); };
  EXPECT_NE(testing::error_of<std::invalid_argument>([&] {
              rl::VecEnv envs(no_view, maps);
            }).find("the prediction factory made no view"),
            std::string::npos);
  rl::VecEnvConfig prior_alone = vec_env_config(pred_config(8, 0.98), 1, 1);
  prior_alone.prediction_as_prior = true;
  EXPECT_NE(testing::error_of<std::invalid_argument>([&] {
              rl::VecEnv envs(prior_alone, maps);
            }).find("prediction_as_prior needs a prediction factory"),
            std::string::npos);
  rl::VecEnvConfig endgame_view = with_oracle(pred_config(8, 0.98), 1, map, 2);
  endgame_view.endgame.fraction = 0.5;
  endgame_view.endgame.teacher = [](const Map&) { return std::vector<std::uint8_t>{}; };
  EXPECT_NE(testing::error_of<std::invalid_argument>([&] {
              rl::VecEnv envs(endgame_view, maps);
            }).find("prediction in the loop takes no end-game starts"),
            std::string::npos);
  // A synthesizer whose map has another size than the observation.
  predict::SynthesizedView short_map(
      [](std::span<const std::uint8_t>, int, int) -> std::optional<Cells> { return Cells(3, sim::kFreeValue); }, 1);
  sim::MappingEnv env(sim::EnvConfig{});
  env.reset(map);
  EXPECT_NE(testing::error_of<std::runtime_error>([&] {
              (void)short_map.synthesized(env.knowledge());
            }).find("the predictor returned 3 cells for a"),
            std::string::npos);
  // A predictor that decides the target from the first sweep: no episode could have a step.
  rl::VecEnvConfig all_free = vec_env_config(pred_config(8, 0.98), 1, 1);
  all_free.prediction = [] {
    return std::make_unique<predict::SynthesizedView>(
        [](std::span<const std::uint8_t> cells, int, int) -> std::optional<Cells> {
          Cells out(cells.begin(), cells.end());
          std::ranges::replace(out, sim::kUnknownValue, sim::kFreeValue);
          return out;
        },
        1);
  };
  EXPECT_NE(testing::error_of<std::runtime_error>([&] {
              rl::VecEnv envs(all_free, maps);
            }).find("already met the target exposure 0.98 with prediction"),
            std::string::npos);
}

}  // namespace
}  // namespace surveyor::learner
