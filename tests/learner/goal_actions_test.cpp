// The goal action space (PpoConfig::goal_max_moves, common/rl/goal_actions.hpp): an action is one of the
// frontier planner's ranked goals, one VecEnv step carries it out as moves, the state is replayed on
// restore, the prior sits on action 0, and an untrained policy with the prior plans as the frontier planner.
#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/maps/generate.hpp"
#include "common/models/model_io.hpp"
#include "common/planning/episode.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/rl/goal_actions.hpp"
#include "common/rl/rollout_worker.hpp"
#include "learner/checkpoint.hpp"
#include "learner/policy_planner.hpp"
#include "tests/learner/ppo_test_support.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::learner {
namespace {

PpoConfig goal_config(int max_moves, float prior) {
  PpoConfig c = testing::small_ppo_config(3, 8, 5);
  c.frontier_prior = prior;
  c.goal_max_moves = max_moves;
  return c;
}

std::vector<Map> d1_maps(int n) { return maps::generate_map_set(maps::MapKind::kD1, n, 100).maps; }

// Saves the checkpoint at `path` as `old_path` with `field` taken out of its ppo.config, as the checkpoints
// written before the field was.
void save_without_config_field(const std::string& path, const std::string& field, const std::string& old_path) {
  models::LoadedModel<models::ActorCritic> raw = models::load_actor_critic(path, 1);
  nlohmann::json config = nlohmann::json::parse(raw.metadata.at("ppo.config"));
  ASSERT_EQ(config.erase(field), 1U);
  raw.metadata["ppo.config"] = config.dump();
  models::save_model(old_path, *raw.model, nullptr, raw.metadata);
}

TEST(GoalActions, ADecisionWalksToTheChosenGoalWithinMaxMoves) {
  const Map map = d1_maps(1)[0];
  sim::EnvConfig ec;
  ec.target_exposure = 1.0;
  sim::MappingEnv env(ec);
  env.reset(map);
  rl::GoalActions goals(rl::goal_action_config(50));
  const planning::PlannerInput in{env.knowledge(), env.agent(), env.rays()};
  goals.decide(in);
  ASSERT_GE(goals.goals().size(), 2U);
  ASSERT_EQ(goals.goal_paths().size(), goals.goals().size());
  EXPECT_EQ(goals.goal_paths()[1].back(), goals.goals()[1]);  // each path ends at its goal
  goals.begin(1);
  int moves = 0;
  while (std::optional<int> m = goals.next_move({env.knowledge(), env.agent(), env.rays()})) {
    EXPECT_FALSE(env.step(*m).collided);
    ASSERT_LT(++moves, 60);
  }
  // Ended on the goal, or early because the goal would expose nothing more from there.
  const int at = env.agent().y * map.width + env.agent().x;
  planning::FrontierPlanner probe(planning::FrontierConfig{});
  EXPECT_TRUE(at == goals.goals()[1] ||
              probe.utility({env.knowledge(), env.agent(), env.rays()}, goals.goals()[1]) == 0);
  EXPECT_GE(moves, 1);
  // At most max_moves moves per decision.
  rl::GoalActions short_walks(rl::goal_action_config(2));
  sim::MappingEnv env2(ec);
  env2.reset(map);
  short_walks.decide({env2.knowledge(), env2.agent(), env2.rays()});
  short_walks.begin(0);
  int n = 0;
  while (std::optional<int> m = short_walks.next_move({env2.knowledge(), env2.agent(), env2.rays()})) {
    (void)env2.step(*m);
    ++n;
  }
  EXPECT_LE(n, 2);
  using testing::error_of;
  EXPECT_NE(error_of<std::invalid_argument>([&] { short_walks.begin(8); }).find("action 8 is outside 0..7"),
            std::string::npos);
  EXPECT_NE(error_of<std::invalid_argument>([&] { short_walks.begin(-1); }).find("action -1 is outside 0..7"),
            std::string::npos);
  EXPECT_NE(error_of<std::invalid_argument>([] {
              rl::GoalActions g(rl::goal_action_config(-1));
            }).find("max_moves = -1 must be in 0..400"),
            std::string::npos);
}

// A rank with no goal (fewer than 8 candidates) means the best goal.
TEST(GoalActions, AMissingRankMeansTheBestGoal) {
  const Map map = testing::map_from_ascii({"        ", " S..... ", "        "});
  sim::EnvConfig ec;
  ec.target_exposure = 1.0;
  ec.sensor = sim::SensorConfig{16, 2};
  sim::MappingEnv a(ec), b(ec);
  a.reset(map);
  b.reset(map);
  rl::GoalActions ga(rl::goal_action_config(10)), gb(rl::goal_action_config(10));
  ga.decide({a.knowledge(), a.agent(), a.rays()});
  gb.decide({b.knowledge(), b.agent(), b.rays()});
  ASSERT_GE(ga.goals().size(), 1U);
  ASSERT_LT(ga.goals().size(), 8U);
  ga.begin(7);
  gb.begin(0);
  EXPECT_EQ(ga.next_move({a.knowledge(), a.agent(), a.rays()}), gb.next_move({b.knowledge(), b.agent(), b.rays()}));
}

// One step of a goal-action VecEnv is the decision's moves: the snapshot holds them, VecEnv::moves counts
// them (what the learner discounts by), and replaying them on a plain env gives the step's reward as their
// sum. Hints are action 0 (the planner's goal).
TEST(GoalActions, AVecEnvStepIsTheDecisionsMovesWithTheirRewardsSummed) {
  const std::vector<Map> maps = d1_maps(2);
  const PpoConfig c = goal_config(6, 5.0F);
  const rl::VecEnvConfig vc = vec_env_config(c, 3, 4);
  rl::VecEnv envs(vc, maps);
  ASSERT_EQ(envs.observation_size(), 64 * 64 * 9);
  EXPECT_TRUE(std::ranges::all_of(envs.hints(), [](std::uint8_t h) { return h == 0; }));
  const rl::VecEnvSnapshot before = envs.snapshot();
  const std::vector<int> actions{0, 3, 7};
  std::vector<float> rewards(3), dones(3);
  std::vector<rl::EpisodeStats> finished;
  envs.step(actions, rewards, dones, finished);
  const rl::VecEnvSnapshot after = envs.snapshot();
  int longer = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const rl::EnvSnapshot& e = after.envs[i];
    ASSERT_EQ(e.map_index, before.envs[i].map_index);
    ASSERT_GE(e.actions.size(), 1U);
    ASSERT_LE(e.actions.size(), 6U);
    longer += e.actions.size() > 1 ? 1 : 0;
    EXPECT_EQ(envs.moves()[i], e.actions.size()) << "env " << i;
    const Map& map = maps[static_cast<std::size_t>(e.map_index)];
    sim::MappingEnv replay(vc.env);
    replay.reset(map, Cell{e.start_cell % map.width, e.start_cell / map.width});
    float sum = 0.0F;
    for (const std::uint8_t m : e.actions) sum += replay.step(m).reward;
    EXPECT_FLOAT_EQ(rewards[i], sum) << "env " << i;
  }
  EXPECT_GE(longer, 1);
}

// A rollout chunk of goal decisions carries each transition's moves, which the learner discounts by.
TEST(GoalActions, ARolloutChunkCarriesTheMovesOfEachDecision) {
  const std::vector<Map> maps = d1_maps(2);
  const PpoConfig c = goal_config(6, 5.0F);
  auto policy = make_policy(c, 1);
  rl::RolloutWorker worker("w", vec_env_config(c, 3, 4), maps, *policy, 4);
  rl::RolloutChunk chunk;
  worker.collect(4, 0, chunk);
  ASSERT_EQ(chunk.moves.size(), chunk.transitions());
  EXPECT_TRUE(std::ranges::all_of(chunk.moves, [](std::uint16_t m) { return m >= 1 && m <= 6; }));
  EXPECT_TRUE(std::ranges::any_of(chunk.moves, [](std::uint16_t m) { return m > 1; }));
}

TEST(GoalActions, RestoreAndThreadsGiveTheSameDecisions) {
  const std::vector<Map> maps = d1_maps(2);
  PpoConfig c = goal_config(5, 5.0F);
  c.target_exposure = 0.6;  // short episodes, so resets happen on the way
  c.env_threads = 2;
  rl::VecEnv two(vec_env_config(c, 3, 9), maps);
  c.env_threads = 1;
  rl::VecEnv one(vec_env_config(c, 3, 9), maps);
  std::vector<int> actions(3);
  std::vector<float> ra(3), rb(3), da(3), db(3);
  std::vector<rl::EpisodeStats> fa, fb;
  auto step_both = [&](int t, rl::VecEnv& a, rl::VecEnv& b) {
    for (int i = 0; i < 3; ++i) actions[static_cast<std::size_t>(i)] = (t * 5 + i * 3) % 8;
    a.step(actions, ra, da, fa);
    b.step(actions, rb, db, fb);
    return ra == rb && da == db;
  };
  auto same = [](const rl::VecEnv& a, const rl::VecEnv& b) {
    return std::ranges::equal(a.hints(), b.hints()) && std::ranges::equal(a.observations(), b.observations());
  };
  for (int t = 0; t < 40; ++t) {
    ASSERT_TRUE(step_both(t, two, one)) << "step " << t;
    ASSERT_TRUE(same(two, one)) << "step " << t;
  }
  EXPECT_FALSE(fa.empty());  // an episode ended and a new one began on the way
  rl::VecEnv restored(vec_env_config(c, 3, 9), maps);
  restored.restore(one.snapshot());
  EXPECT_TRUE(same(restored, one));
  for (int t = 40; t < 70; ++t) {
    ASSERT_TRUE(step_both(t, restored, one)) << "step " << t;
    ASSERT_TRUE(same(restored, one)) << "step " << t;
  }
}

// Untrained, greedy and with the prior, a goal policy always takes action 0, "follow the planner", which
// ends whenever the planner's best goal changes: it moves as a frontier planner re-planning every move does,
// whatever max_moves is (the reference forgets its previous goal every move, as the ranking does).
TEST(GoalActions, AnUntrainedGreedyPolicyWithThePriorPlansAsTheFrontierPlanner) {
  const std::vector<Map> maps = d1_maps(2);
  sim::EnvConfig env;
  env.target_exposure = 0.98;
  testing::ResetEveryMove frontier;
  for (const int max_moves : {1, 16}) {
    PolicyPlanner ppo(make_policy(goal_config(max_moves, 5.0F), 1), PolicyPlannerOptions{});
    for (const Map& map : maps) {
      const planning::EpisodeRecord a = planning::run_episode(ppo, map, env);
      const planning::EpisodeRecord b = planning::run_episode(frontier, map, env);
      EXPECT_EQ(a.path, b.path) << map.name << ", max_moves " << max_moves;
      EXPECT_TRUE(a.success);
      // Every decision was action 0, the planner's own goal, and the episode record counts them.
      ASSERT_EQ(a.decisions.size(), 8U);
      EXPECT_GT(a.decisions[0], 0);
      EXPECT_TRUE(std::all_of(a.decisions.begin() + 1, a.decisions.end(), [](int d) { return d == 0; }));
      EXPECT_TRUE(b.decisions.empty());
    }
    EXPECT_NE(ppo.name().find(fmt::format("goal actions (<= {} moves each, ranked with tour weight 0.03)", max_moves)),
              std::string::npos)
        << ppo.name();
  }
}

TEST(GoalActions, MismatchedSettingsAreRefusedWithTheirNames) {
  PpoConfig c = goal_config(8, 0.0F);
  c.goal_max_moves = -1;
  EXPECT_NE(testing::validation_message(c).find("'goal_max_moves' = -1 is outside 0..max_steps"), std::string::npos)
      << testing::validation_message(c);
  c.goal_max_moves = 401;
  EXPECT_NE(testing::validation_message(c).find("'goal_max_moves' = 401"), std::string::npos);
  c.goal_max_moves = 8;
  EXPECT_EQ(testing::validation_message(c), "accepted");
  const std::vector<Map> maps{testing::empty_room(20, 14)};
  rl::VecEnvConfig v = vec_env_config(c, 2, 1);
  v.observation.goal_channels = 0;
  try {
    rl::VecEnv envs(v, maps);
    ADD_FAILURE() << "goal actions without goal channels were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("goal_channels = 0 must be 8 with goal actions"), std::string::npos)
        << e.what();
  }
  v = vec_env_config(c, 2, 1);
  v.hint_planner = [] { return std::make_unique<planning::FrontierPlanner>(planning::FrontierConfig{}); };
  EXPECT_NE(testing::error_of<std::invalid_argument>([&] { rl::VecEnv envs(v, maps); }).find("take no hint planner"),
            std::string::npos);
  // A policy whose image has goal channels but whose actions are moves (and the reverse).
  auto goal_policy = make_policy(c, 1);
  models::ActorCriticConfig net = goal_policy->model().config();
  EXPECT_NE(testing::error_of<std::invalid_argument>([&] {
              rl::Policy p(std::make_unique<models::ActorCritic>(net), goal_policy->observation(), 0.0F);
            }).find("goal_channels = 8 do not fit move actions (0)"),
            std::string::npos);
  PpoConfig moves = c;
  moves.goal_max_moves = 0;
  auto move_policy = make_policy(moves, 1);
  const models::ActorCriticConfig move_net = move_policy->model().config();
  EXPECT_NE(testing::error_of<std::invalid_argument>([&] {
              rl::Policy p(std::make_unique<models::ActorCritic>(move_net), move_policy->observation(), 0.0F,
                           rl::goal_action_config(8));
            }).find("goal_channels = 0 do not fit goal actions (8)"),
            std::string::npos);
  // A checkpoint keeps the setting: the loaded policy decides among goals.
  const std::string path = ::testing::TempDir() + "goal_policy.safetensors";
  save_policy_checkpoint(path, *goal_policy, nullptr, PolicyCheckpoint{c, {}, "test", {}});
  EXPECT_EQ(load_policy_checkpoint(path, 1).policy->goal_actions().max_moves, 8);
}

// The planner whose goals a policy ranks travels in its checkpoint, so a later change of the planner's default
// does not change how a shipped policy decides; a checkpoint from before the field was trained around a planner
// without the tour weight and loads with 0.
TEST(GoalActions, ACheckpointRanksWithThePlannerItWasTrainedAround) {
  PpoConfig c = goal_config(8, 4.0F);
  c.planner_tour_weight = 0.01;
  auto policy = make_policy(c, 1);
  EXPECT_EQ(policy->goal_actions().ranking.tour_weight, 0.01);
  const std::string path = ::testing::TempDir() + "ranking_policy.safetensors";
  save_policy_checkpoint(path, *policy, nullptr, PolicyCheckpoint{c, {}, "test", {}});
  const LoadedPolicy loaded = load_policy_checkpoint(path, 1);
  EXPECT_EQ(loaded.info.config.planner_tour_weight, 0.01);
  EXPECT_EQ(loaded.policy->goal_actions().ranking.tour_weight, 0.01);
  EXPECT_EQ(hint_planner_config(loaded.info.config).lookahead_top_k, planning::FrontierConfig{}.lookahead_top_k);

  // The same file with the field taken out of its ppo.config, as the checkpoints written before it.
  const std::string old_path = ::testing::TempDir() + "ranking_policy_old.safetensors";
  ASSERT_NO_FATAL_FAILURE(save_without_config_field(path, "planner_tour_weight", old_path));
  const LoadedPolicy old = load_policy_checkpoint(old_path, 1);
  EXPECT_EQ(old.info.config.planner_tour_weight, 0.0);
  EXPECT_EQ(old.policy->goal_actions().ranking.tour_weight, 0.0);

  PpoConfig bad = c;
  bad.planner_tour_weight = -0.5;
  EXPECT_EQ(testing::validation_message(bad), "config field 'planner_tour_weight' = -0.5 must be finite and >= 0");
}

// The ranking planner's lambda travels the same way; a checkpoint from before the field loads with 0.3, the
// planner's default then (and now).
TEST(GoalActions, ACheckpointKeepsTheRankingPlannersLambda) {
  PpoConfig c = goal_config(8, 4.0F);
  c.planner_lambda = 0.15;
  auto policy = make_policy(c, 1);
  EXPECT_EQ(policy->goal_actions().ranking.lambda, 0.15);
  const std::string path = ::testing::TempDir() + "lambda_policy.safetensors";
  save_policy_checkpoint(path, *policy, nullptr, PolicyCheckpoint{c, {}, "test", {}});
  EXPECT_EQ(load_policy_checkpoint(path, 1).policy->goal_actions().ranking.lambda, 0.15);
  const std::string old_path = ::testing::TempDir() + "lambda_policy_old.safetensors";
  ASSERT_NO_FATAL_FAILURE(save_without_config_field(path, "planner_lambda", old_path));
  EXPECT_EQ(load_policy_checkpoint(old_path, 1).policy->goal_actions().ranking.lambda, 0.3);
  PpoConfig bad = c;
  bad.planner_lambda = -1.0;
  EXPECT_EQ(testing::validation_message(bad), "config field 'planner_lambda' = -1 must be finite and >= 0");
}

// Planner actions (goal_lambdas): action k's goal is the best of the ranking planner with the k-th lambda and
// no end game (action 0: the ranking planner itself), at every decision of an episode that cycles through
// the actions, and a decision is max_moves moves; always taking one action moves as that planner re-planning
// every move.
constexpr const char* kLambdas = "0.05,0.1,0.15,0.2,0.45,0.7,1";
constexpr std::array<double, 7> kLambdaValues{0.05, 0.1, 0.15, 0.2, 0.45, 0.7, 1.0};

planning::FrontierConfig planner_of(const planning::FrontierConfig& ranking, int action) {
  planning::FrontierConfig c = ranking;
  if (action > 0) {
    c.lambda = kLambdaValues[static_cast<std::size_t>(action - 1)];
    c.end_lambda = -1.0;
  }
  return c;
}

// Takes the same goal action at every decision.
class AlwaysAction final : public planning::Planner {
 public:
  AlwaysAction(const rl::GoalActionConfig& config, int action) : goals_(config), action_(action) {}
  [[nodiscard]] std::string name() const override { return "always one goal action"; }
  void reset() override { goals_.begin_episode(); }
  std::optional<int> act(const planning::PlannerInput& input) override {
    if (std::optional<int> move = goals_.next_move(input)) return move;
    goals_.decide(input);
    if (!goals_.has_goals()) return std::nullopt;
    goals_.begin(action_);
    return goals_.next_move(input);
  }

 private:
  rl::GoalActions goals_;
  int action_;
};

TEST(GoalActions, PlannerActionsAreTheGoalsOfThePlannerPerLambda) {
  PpoConfig c = goal_config(16, 4.0F);
  c.planner_lambda = 0.3;
  c.goal_lambdas = kLambdas;
  const rl::GoalActionConfig config = vec_env_config(c, 1, 0).goal_actions;
  ASSERT_TRUE(config.planner_actions());
  ASSERT_EQ(config.lambdas, std::vector<double>(kLambdaValues.begin(), kLambdaValues.end()));
  const Map map = d1_maps(1)[0];
  sim::EnvConfig ec;
  ec.target_exposure = 0.98;
  sim::MappingEnv env(ec);
  env.reset(map);
  rl::GoalActions goals(config);
  int decisions = 0, distinct = 0;
  while (!env.done()) {
    const planning::PlannerInput in{env.knowledge(), env.agent(), env.rays()};
    goals.decide(in);
    ASSERT_TRUE(goals.has_goals());
    ASSERT_EQ(goals.goals().size(), 8U);
    for (int a = 0; a < rl::kGoalActions; ++a) {
      planning::FrontierPlanner fresh(planner_of(config.ranking, a));
      ASSERT_EQ(goals.goals()[static_cast<std::size_t>(a)], fresh.ranked_goals(in, 1).at(0))
          << "decision " << decisions << ", action " << a;
    }
    distinct += std::set<int>(goals.goals().begin(), goals.goals().end()).size() > 1 ? 1 : 0;
    goals.begin(decisions % rl::kGoalActions);
    int moves = 0;
    while (std::optional<int> m = goals.next_move({env.knowledge(), env.agent(), env.rays()})) {
      ASSERT_FALSE(env.step(*m).collided);
      ++moves;
      if (env.done()) break;
    }
    if (!env.done()) {
      ASSERT_EQ(moves, 16) << "decision " << decisions;  // the planner drives max_moves moves
    }
    ++decisions;
  }
  EXPECT_GT(decisions, 12);
  EXPECT_GT(distinct, 6);  // the lambdas disagree often enough for the check to mean something

  for (const int action : {0, 3, 7}) {
    AlwaysAction always(config, action);
    testing::ResetEveryMove reference(planner_of(config.ranking, action));
    const planning::EpisodeRecord a = planning::run_episode(always, map, ec);
    const planning::EpisodeRecord b = planning::run_episode(reference, map, ec);
    EXPECT_EQ(a.path, b.path) << "action " << action;
    EXPECT_GT(a.path.size(), 100U) << "action " << action;  // a whole episode (lambda 1 may not finish it)
  }
  PolicyPlanner ppo(make_policy(c, 1), PolicyPlannerOptions{});
  EXPECT_NE(ppo.name().find("planner actions (lambda 0.3, then 0.05, 0.1, 0.15, 0.2, 0.45, 0.7, 1)"), std::string::npos)
      << ppo.name();
}

TEST(GoalActions, PlannerLambdasAreCheckedAndKeptInTheCheckpoint) {
  PpoConfig c = goal_config(8, 4.0F);
  c.goal_lambdas = kLambdas;
  EXPECT_EQ(testing::validation_message(c), "accepted");
  const std::string path = ::testing::TempDir() + "planner_actions.safetensors";
  save_policy_checkpoint(path, *make_policy(c, 1), nullptr, PolicyCheckpoint{c, {}, "test", {}});
  EXPECT_EQ(load_policy_checkpoint(path, 1).policy->goal_actions().lambdas,
            std::vector<double>(kLambdaValues.begin(), kLambdaValues.end()));
  // A checkpoint from before the field ranks its goals.
  const std::string old_path = ::testing::TempDir() + "planner_actions_old.safetensors";
  ASSERT_NO_FATAL_FAILURE(save_without_config_field(path, "goal_lambdas", old_path));
  EXPECT_FALSE(load_policy_checkpoint(old_path, 1).policy->goal_actions().planner_actions());

  auto message = [&](const std::string& lambdas, int max_moves) {
    PpoConfig bad = c;
    bad.goal_lambdas = lambdas;
    bad.goal_max_moves = max_moves;
    return testing::validation_message(bad);
  };
  EXPECT_EQ(message(kLambdas, 0),
            std::string("config field 'goal_lambdas' = ") + kLambdas + " needs goal actions (goal_max_moves > 0)");
  EXPECT_EQ(message("0.1,0.2", 8), "config field 'goal_lambdas' = 0.1,0.2 must hold 7 lambdas");
  auto not_a_list = [](const std::string& lambdas) {
    return "config field 'goal_lambdas': '" + lambdas + "' is not a comma-separated list of numbers";
  };
  EXPECT_EQ(message("0.1,0.2,0.3,x,0.5,0.6,0.7", 8), not_a_list("0.1,0.2,0.3,x,0.5,0.6,0.7"));
  EXPECT_EQ(message("0.1,0.2,0.3,0.4,0.5,0.6,0.7x", 8), not_a_list("0.1,0.2,0.3,0.4,0.5,0.6,0.7x"));
  EXPECT_EQ(message("0.1,0.2,0.3,inf,0.5,0.6,0.7", 8), not_a_list("0.1,0.2,0.3,inf,0.5,0.6,0.7"));
  EXPECT_EQ(message("0.1,0.2,0.3,0.4,0.5,0.6,", 8),
            "config field 'goal_lambdas' = 0.1,0.2,0.3,0.4,0.5,0.6, must hold 7 lambdas");
  EXPECT_EQ(message("0.1,0.2,0.3,-0.4,0.5,0.6,0.7", 8),
            "config field 'goal_lambdas' = 0.1,0.2,0.3,-0.4,0.5,0.6,0.7 must be >= 0");
  // The action space checks its own settings too.
  rl::GoalActionConfig g = rl::goal_action_config(8);
  g.lambdas = {0.1, 0.2};
  EXPECT_EQ(testing::error_of<std::invalid_argument>([&] { rl::GoalActions a(g); }),
            "goal actions: 2 planner lambdas given, planner actions take 7");
  g.lambdas = {0.1, 0.2, 0.3, std::nan(""), 0.5, 0.6, 0.7};
  EXPECT_EQ(testing::error_of<std::invalid_argument>([&] { rl::GoalActions a(g); }),
            "goal actions: planner lambda nan must be finite and >= 0");
}

}  // namespace
}  // namespace surveyor::learner
