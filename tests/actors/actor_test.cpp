// The actor in-process: distinct seeds per actor, and an actor with no learner gives up by itself after
// learner_timeout_seconds instead of waiting forever (no orphans).
#include "actors/actor.hpp"

#include <unistd.h>

#include <chrono>
#include <set>

#include <gtest/gtest.h>

#include "tests/support/test_maps.hpp"

namespace surveyor::actors {
namespace {

TEST(Actor, EveryActorOfARunGetsItsOwnSeed) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 64; ++i) seeds.insert(actor_seed(1, i));
  EXPECT_EQ(seeds.size(), 64U);
  EXPECT_EQ(actor_seed(1, 3), actor_seed(1, 3));
  EXPECT_NE(actor_seed(1, 3), actor_seed(2, 3));
}

TEST(Actor, ExitsByItselfWhenNoLearnerEverAppears) {
  ActorOptions o;
  o.config.ppo.obs_window = 64;
  o.config.ppo.obs_output = 64;
  o.config.ppo.num_envs = 2;
  o.config.ppo.num_steps = 8;
  o.config.dist.learner_timeout_seconds = 1.0;
  o.run = "Actor.NoLearner-" + std::to_string(::getpid());
  o.actor_id = "lonely";
  o.maps = {testing::empty_room(10, 10)};
  const auto t0 = std::chrono::steady_clock::now();
  const ActorResult r = run_actor(o);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit, ActorExit::kLearnerGone);
  EXPECT_EQ(r.chunks, 0U);
  EXPECT_GE(seconds, 1.0);
  EXPECT_LT(seconds, 10.0);
}

}  // namespace
}  // namespace surveyor::actors
