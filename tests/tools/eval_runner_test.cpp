// tools::run_on_maps: the episodes come back in map order, and a sampled policy's episodes are the same on any
// number of threads, because each episode's draws start from its map's index (Planner::seed_episode), not from
// wherever the thread's stream stood after the maps it happened to pull before.
#include "tools/eval_runner.hpp"

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "learner/checkpoint.hpp"
#include "learner/policy_planner.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::tools {
namespace {

std::vector<Map> rooms() {
  std::vector<Map> maps;
  maps.reserve(6);
  for (int i = 0; i < 6; ++i) maps.push_back(testing::empty_room(14 + i, 10 + i));
  return maps;
}

sim::EnvConfig env_config() {
  sim::EnvConfig c;
  c.target_exposure = 0.98;
  c.max_steps = 40;  // an untrained policy walks at random: every episode uses its whole budget of draws
  return c;
}

// An untrained policy, sampled: close to a uniform draw among the eight moves at every state.
PlannerFactory sampled_policy(std::uint64_t seed) {
  return [seed] {
    learner::PpoConfig config;
    config.obs_window = 64;
    config.obs_output = 64;
    learner::PolicyPlannerOptions options;
    options.sample = true;
    options.seed = seed;
    return std::make_unique<learner::PolicyPlanner>(learner::make_policy(config, 1), options);
  };
}

using Paths = std::vector<std::vector<Cell>>;

Paths paths_of(const std::vector<planning::EpisodeRecord>& records) {
  Paths paths;
  for (const auto& r : records) paths.push_back(r.path);
  return paths;
}

TEST(EvalRunner, SampledEpisodesAreTheSameOnOneAndOnTwoThreads) {
  const std::vector<Map> maps = rooms();
  const Paths one = paths_of(run_on_maps(sampled_policy(7), maps, env_config(), 1, ""));
  ASSERT_EQ(one.size(), maps.size());
  for (int repeat = 0; repeat < 3; ++repeat)
    EXPECT_EQ(paths_of(run_on_maps(sampled_policy(7), maps, env_config(), 2, "")), one) << "repeat " << repeat;
}

TEST(EvalRunner, AnEpisodesDrawsDependOnItsMapIndexAndTheSeedOnly) {
  const std::vector<Map> maps = rooms();
  const std::vector<planning::EpisodeRecord> records = run_on_maps(sampled_policy(7), maps, env_config(), 1, "");
  // The last map on a fresh planner, seeded as the runner seeds it, walks the path it walked after five episodes.
  auto fresh = sampled_policy(7)();
  fresh->seed_episode(maps.size() - 1);
  EXPECT_EQ(planning::run_episode(*fresh, maps.back(), env_config()).path, records.back().path);
  // The draws are really drawn: another seed walks other paths, and so does the same map under another index.
  EXPECT_NE(paths_of(run_on_maps(sampled_policy(8), maps, env_config(), 1, "")), paths_of(records));
  fresh->seed_episode(0);
  EXPECT_NE(planning::run_episode(*fresh, maps.back(), env_config()).path, records.back().path);
}

}  // namespace
}  // namespace surveyor::tools
