// The PPO policy as a planner: the frontier fallback takes over a policy that stalls and keeps control
// for the rest of the episode.
#include "learner/policy_planner.hpp"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/planning/episode.hpp"
#include "learner/checkpoint.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::learner {
namespace {

constexpr int kWest = 6;  // common/grid/moves.hpp: dx -1, dy 0

// A policy whose every decision is "move west": all weights zero but the head's bias for that move.
std::unique_ptr<rl::Policy> always_west() {
  PpoConfig config;
  config.obs_window = 64;
  config.obs_output = 64;
  auto policy = make_policy(config, 1);
  nn::ParameterStore& p = policy->parameters();
  std::fill(p.values().begin(), p.values().end(), 0.0F);
  p.value(p.find("head.bias"))[kWest] = 10.0F;
  return policy;
}

// A 60-cell corridor with the start at its west end: moving west presses against the wall forever.
Map corridor() {
  const std::string outside(62, ' ');
  const std::string row = " " + std::string(60, '.') + " ";
  std::vector<std::string> rows{outside, row, row, row, outside};
  rows[2][1] = 'S';
  return testing::map_from_ascii(rows, "corridor");
}

sim::EnvConfig env_config() {
  sim::EnvConfig c;
  c.target_exposure = 0.98;
  c.max_steps = 200;
  return c;
}

TEST(PolicyPlanner, AStalledPolicyNeverFinishesOnItsOwn) {
  PolicyPlanner planner(always_west(), PolicyPlannerOptions{});
  const planning::EpisodeRecord r = planning::run_episode(planner, corridor(), env_config());
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.steps, 200);
  EXPECT_EQ(planner.fallback_moves(), 0);
}

TEST(PolicyPlanner, FallbackTakesOverAfterTheStallAndKeepsControl) {
  PolicyPlannerOptions options;
  options.fallback_after = 3;
  PolicyPlanner planner(always_west(), options);
  const planning::EpisodeRecord r = planning::run_episode(planner, corridor(), env_config());
  ASSERT_TRUE(r.success) << r.final_exposure;
  // The policy decides the first moves into the wall (the first exposes nothing new either), then the frontier
  // planner every remaining move: handing back at the first new cell would have sent the agent west again.
  EXPECT_LE(r.steps - planner.fallback_moves(), options.fallback_after + 1);
  EXPECT_GE(planner.fallback_moves(), 20);
  EXPECT_EQ(r.fallback_moves, planner.fallback_moves());
  for (std::size_t i = 1; i < r.path.size(); ++i) EXPECT_GE(r.path[i].x, r.path[i - 1].x) << "moved west at step " << i;
}

}  // namespace
}  // namespace surveyor::learner
