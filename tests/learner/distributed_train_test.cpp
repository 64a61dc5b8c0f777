// surveyor-learner and surveyor-actor end to end on loopback, each test in a private run: training over
// DDS, late joiners, dead actors, stale and malformed chunks, run isolation, actors outliving no learner,
// and resume after a SIGKILL with exactly continued counters.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/dds/writer.hpp"
#include "common/rl/rollout_worker.hpp"
#include "learner/checkpoint.hpp"
#include "learner/distributed_learner.hpp"
#include "learner/wire_conversion.hpp"
#include "tests/learner/distributed_test_support.hpp"

namespace surveyor::learner {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::exit_code;
using testing::StatusWatcher;
using testing::TestRun;

std::vector<nlohmann::json> json_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(DistributedTraining, LearnerAndTwoActorsTrainEndToEndAndActorsLeaveAfterIt) {
  testing::TempDir dir;
  TestRun run(dir, testing::tiny_run_config(5));
  // The actors first (they heartbeat while waiting for weights), so that both are there when training
  // starts: on an idle host the five updates take well under a second.
  StatusWatcher watch(run.run());
  auto a0 = run.actor(0);
  auto a1 = run.actor(1);
  for (const char* id : {"actor-0", "actor-1"}) {
    ASSERT_TRUE(watch.wait_for_actor([&](const wire::ActorStatus& s) { return s.actor_id == id; }, 30s)) << id;
  }
  auto learner = run.learner();
  const auto done = learner->wait_for_exit(90s);
  ASSERT_TRUE(done.has_value()) << learner->log();
  EXPECT_EQ(exit_code(*done), 0) << learner->log();
  // The budget: 5 updates of >= 32 transitions (chunks are whole: 16 per chunk here, so exactly 32).
  const auto ckpt = latest_checkpoint(run.run_dir() / "checkpoints");
  ASSERT_FALSE(ckpt.empty());
  const LoadedPolicy p = load_policy_checkpoint(ckpt, 1);
  EXPECT_EQ(p.info.counters.updates, 5);
  EXPECT_EQ(p.info.counters.env_steps, 5 * 32);
  EXPECT_EQ(p.info.counters.policy_version, 5U);
  // Both actors contributed and the weights moved.
  EXPECT_NE(learner->log().find("actor 'actor-0' joined"), std::string::npos) << learner->log();
  EXPECT_NE(learner->log().find("actor 'actor-1' joined"), std::string::npos) << learner->log();
  auto fresh = make_policy(run.config().ppo, 1);
  const auto w0 = fresh->parameters().values();
  EXPECT_FALSE(std::equal(w0.begin(), w0.end(), p.policy->parameters().values().begin()));
  const auto metrics = json_lines(run.run_dir() / "metrics.jsonl");
  EXPECT_EQ(metrics.size(), 5U);
  const auto dist = json_lines(run.run_dir() / "distributed.jsonl");
  ASSERT_EQ(dist.size(), 5U);
  EXPECT_TRUE(dist.back().contains("policy_lag/histogram"));
  // The policy lag stays small: actors send at most one batch per weights version and the learner trains on
  // the freshest chunks (it used to grow by one per update, every chunk collected with version 0).
  for (const auto& line : dist) EXPECT_LE(line["policy_lag/max"].get<std::uint64_t>(), 2U) << line.dump();
  // The learner is gone: the actors exit by themselves (learner_timeout_seconds 3) with status 0.
  for (auto* a : {a0.get(), a1.get()}) {
    const auto st = a->wait_for_exit(20s);
    ASSERT_TRUE(st.has_value()) << a->log();
    EXPECT_EQ(exit_code(*st), 0) << a->log();
    EXPECT_NE(a->log().find("learner gone"), std::string::npos) << a->log();
    // ... having switched to weights the learner trained (the last version it loaded is not the initial one).
    EXPECT_EQ(a->log().find("(last v0)"), std::string::npos) << a->log();
  }
}

TEST(DistributedTraining, LateActorGetsTheLatestWeightsAndAKilledActorIsNoticed) {
  testing::TempDir dir;
  TestRun run(dir, testing::tiny_run_config(100000));
  StatusWatcher watch(run.run());
  auto learner = run.learner();
  auto a0 = run.actor(0);
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.update >= 3 && s.actors_alive == 1; }, 60s))
      << learner->log();
  // A late joiner starts on the current weights (transient-local), not on version 0.
  const std::uint64_t version_at_join = watch.latest().policy_version;
  auto a1 = run.actor(1);
  ASSERT_TRUE(watch.wait_for_actor(
      [&](const wire::ActorStatus& s) { return s.actor_id == "actor-1" && s.policy_version >= version_at_join; }, 30s))
      << a1->log();
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.actors_alive == 2; }, 30s))
      << learner->log();
  // SIGKILL one: the learner notices within the liveliness lease and keeps training on the other.
  a0->kill(SIGKILL);
  const auto killed_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.actors_alive == 1; }, 15s))
      << learner->log();
  EXPECT_LT(std::chrono::steady_clock::now() - killed_at, 6s);
  const std::uint64_t update_after_kill = watch.latest().update;
  ASSERT_TRUE(watch.wait_until([&](const wire::LearnerStatus& s) { return s.update >= update_after_kill + 3; }, 60s))
      << learner->log();
  EXPECT_TRUE(learner->running());
}

TEST(DistributedTraining, StaleAndMalformedChunksAreCountedAndTheLearnerGoesOn) {
  testing::TempDir dir;
  RunConfig config = testing::tiny_run_config(100000);
  config.dist.max_policy_lag = 1;
  TestRun run(dir, config);
  StatusWatcher watch(run.run());
  auto learner = run.learner();
  auto a0 = run.actor(0);
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.update >= 3; }, 60s)) << learner->log();

  // This test publishes chunks itself, as a misbehaving actor would.
  dds::Participant participant;
  dds::RunScope scope(participant, run.run());
  dds::Writer<wire::TrajectoryTopic> writer(scope, dds::trajectory_qos(config.dist.trajectory_limits()));
  ASSERT_TRUE(writer.wait_for_readers(1, 10s));
  auto policy = make_policy(config.ppo, 1);
  std::vector<Map> maps{testing::empty_room(18, 12)};
  rl::RolloutWorker worker("rogue", vec_env_config(config.ppo, 2, 1), maps, *policy, 1);
  rl::RolloutChunk chunk;
  worker.collect(config.ppo.num_steps, 0, chunk);
  wire::TrajectoryChunk good;
  to_wire(chunk, config.ppo.obs_output, good);
  const wire::LearnerStatus before = watch.latest();
  wire::TrajectoryChunk stale = good;  // version 0, the learner is at >= 3 with max lag 1
  wire::TrajectoryChunk nan_reward = good;
  nan_reward.rewards[0] = std::numeric_limits<float>::quiet_NaN();
  wire::TrajectoryChunk short_values = good;
  short_values.values.resize(3);
  wire::TrajectoryChunk future = good;
  future.policy_version = 1'000'000;
  wire::TrajectoryChunk oversized = good;
  oversized.num_envs = 5000;
  for (const auto* c : {&stale, &nan_reward, &short_values, &future, &oversized}) writer.publish(*c);
  ASSERT_TRUE(writer.wait_for_acks(10s));
  ASSERT_TRUE(watch.wait_until(
      [&](const wire::LearnerStatus& s) {
        return s.chunks_dropped >= before.chunks_dropped + 1 && s.chunks_rejected >= before.chunks_rejected + 4;
      },
      20s))
      << learner->log();
  const std::uint64_t update = watch.latest().update;
  ASSERT_TRUE(watch.wait_until([&](const wire::LearnerStatus& s) { return s.update >= update + 2; }, 60s))
      << learner->log();
  EXPECT_TRUE(learner->running());
  const std::string log = learner->log();
  for (const char* reason : {"non_finite", "wrong_length", "future_policy", "oversized"}) {
    EXPECT_NE(log.find(reason), std::string::npos) << reason << "\n" << log;
  }
}

TEST(DistributedTraining, TwoRunsOnOneMachineDoNotExchangeSamples) {
  testing::TempDir dir_a;
  testing::TempDir dir_b;
  TestRun a(dir_a, testing::tiny_run_config(100000), "-a");
  TestRun b(dir_b, testing::tiny_run_config(100000), "-b");
  ASSERT_NE(a.run(), b.run());
  StatusWatcher watch_a(a.run());
  StatusWatcher watch_b(b.run());
  auto learner_a = a.learner();  // no actors in run A
  auto learner_b = b.learner();
  auto actor_b = b.actor(0);
  ASSERT_TRUE(
      watch_b.wait_until([](const wire::LearnerStatus& s) { return s.update >= 3 && s.actors_alive == 1; }, 60s))
      << learner_b->log();
  ASSERT_TRUE(watch_a.wait_until([](const wire::LearnerStatus&) { return true; }, 10s)) << learner_a->log();
  EXPECT_EQ(watch_a.latest().chunks_accepted, 0U);
  EXPECT_EQ(watch_a.latest().chunks_rejected, 0U);
  EXPECT_EQ(watch_a.latest().actors_alive, 0U);
  EXPECT_EQ(watch_a.latest().update, 0U);
  EXPECT_EQ(watch_a.latest().run, a.run());
  EXPECT_EQ(watch_b.latest().run, b.run());
}

TEST(DistributedTraining, ActorExitsWhenItsLearnerIsKilled) {
  testing::TempDir dir;
  TestRun run(dir, testing::tiny_run_config(100000));
  StatusWatcher watch(run.run());
  auto learner = run.learner();
  auto a0 = run.actor(0);
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.update >= 2; }, 60s)) << learner->log();
  learner->kill(SIGKILL);
  const auto st = a0->wait_for_exit(30s);  // 2 s liveliness lease + 3 s learner_timeout_seconds + a chunk
  ASSERT_TRUE(st.has_value()) << a0->log();
  EXPECT_EQ(exit_code(*st), 0);
  EXPECT_NE(a0->log().find("learner gone"), std::string::npos) << a0->log();
}

// The fault drill: kill an actor (training goes on, alive count says so), restart it (it rejoins on
// the latest weights), SIGKILL the learner and resume it (counters continue exactly, no corrupt checkpoint).
TEST(DistributedTraining, FaultDrillKillRestartAndResumeKeepCounters) {
  testing::TempDir dir;
  RunConfig config = testing::tiny_run_config(100000);
  config.ppo.checkpoint_every = 2;
  config.ppo.keep_checkpoints = 3;
  config.dist.learner_timeout_seconds = 60.0;  // the actors wait for the resumed learner
  TestRun run(dir, config);
  StatusWatcher watch(run.run());
  auto learner = run.learner();
  auto a0 = run.actor(0);
  auto a1 = run.actor(1);
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.update >= 2 && s.actors_alive == 2; }, 60s))
      << learner->log();
  a1->kill(SIGKILL);
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.actors_alive == 1; }, 15s))
      << learner->log();
  const std::uint64_t u = watch.latest().update;
  ASSERT_TRUE(watch.wait_until([&](const wire::LearnerStatus& s) { return s.update >= u + 2; }, 60s)) << learner->log();
  EXPECT_EQ(watch.latest().actors_alive, 1U);
  // The one actor left fills each batch on its own with the current weights: the lag stays small.
  EXPECT_LE(watch.latest().policy_lag_max, 2.0F);
  a1 = run.actor(1);  // restarted: rejoins on the current weights
  const std::uint64_t v = watch.latest().policy_version;
  ASSERT_TRUE(watch.wait_for_actor(
      [&](const wire::ActorStatus& s) { return s.actor_id == "actor-1" && s.policy_version >= v; }, 30s));
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.actors_alive == 2 && s.update >= 7; }, 60s))
      << learner->log();

  const pid_t killed_pid = learner->pid();
  learner->kill(SIGKILL);
  ASSERT_TRUE(learner->wait_for_exit(10s).has_value());
  // Every checkpoint left behind loads (atomic writes: no torn file), at most keep_checkpoints of them. A kill
  // during a write may leave its temporary file (".update_N.safetensors.tmp.PID"), never a torn checkpoint.
  auto checkpoint_files = [&](bool temporary) {
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(run.run_dir() / "checkpoints")) {
      const std::string name = e.path().filename().string();
      const bool killed_write = name.starts_with(".update_") && name.ends_with(".tmp." + std::to_string(killed_pid));
      if (temporary ? killed_write : (name.starts_with("update_") && name.ends_with(".safetensors")))
        out.push_back(e.path());
    }
    return out;
  };
  // A kill between a checkpoint's write and the removal of the oldest one leaves one more (checked below: the
  // resumed learner's saves remove it).
  const auto files = checkpoint_files(false);
  EXPECT_LE(files.size(), 4U);
  for (const auto& f : files) EXPECT_NO_THROW((void)load_policy_checkpoint(f, 1)) << f;
  const auto ckpt = latest_checkpoint(run.run_dir() / "checkpoints");
  ASSERT_FALSE(ckpt.empty());
  const TrainingCounters saved = load_policy_checkpoint(ckpt, 1).info.counters;
  EXPECT_EQ(saved.updates % 2, 0);

  auto resumed = run.learner({"--resume"}, "learner-resumed.log");
  ASSERT_TRUE(watch.wait_until(
      [&](const wire::LearnerStatus& s) {
        return s.update >= static_cast<std::uint64_t>(saved.updates) + 3 && s.actors_alive >= 1;
      },
      90s))
      << resumed->log();
  EXPECT_NE(resumed->log().find("resumed"), std::string::npos) << resumed->log();
  EXPECT_TRUE(checkpoint_files(true).empty()) << "the resumed learner removes the killed one's unfinished write\n"
                                              << resumed->log();
  // The resumed learner starts from the checkpoint's counters, and its first update continues them exactly.
  EXPECT_NE(resumed->log().find(fmt::format("at update {} ({} env steps, weights v{})", saved.updates, saved.env_steps,
                                            saved.policy_version)),
            std::string::npos)
      << resumed->log();
  const auto lines = json_lines(run.run_dir() / "distributed.jsonl");
  const nlohmann::json* first = nullptr;  // the last line for update saved + 1 is the resumed learner's
  for (const auto& line : lines) {
    if (line["update"].get<std::int64_t>() == saved.updates + 1) first = &line;
  }
  ASSERT_NE(first, nullptr);
  EXPECT_EQ((*first)["env_steps"].get<std::int64_t>(), saved.env_steps + 32);
  EXPECT_EQ((*first)["policy_version"].get<std::uint64_t>(), saved.policy_version + 1);
  // The actors that outlived the learner picked up the resumed weights and carried on.
  EXPECT_TRUE(a0->running());
  EXPECT_TRUE(a1->running());
  // Stopped cleanly, the resumed learner leaves at most keep_checkpoints periodic checkpoints.
  resumed->kill(SIGTERM);
  ASSERT_TRUE(resumed->wait_for_exit(30s).has_value()) << resumed->log();
  EXPECT_LE(checkpoint_files(false).size(), 3U) << resumed->log();
}

TEST(DistributedTraining, SigtermCheckpointsAndExitsZero) {
  testing::TempDir dir;
  TestRun run(dir, testing::tiny_run_config(100000));
  StatusWatcher watch(run.run());
  auto learner = run.learner();
  auto a0 = run.actor(0);
  ASSERT_TRUE(watch.wait_until([](const wire::LearnerStatus& s) { return s.update >= 3; }, 60s)) << learner->log();
  learner->kill(SIGTERM);
  const auto st = learner->wait_for_exit(30s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(exit_code(*st), 0) << learner->log();
  const auto ckpt = latest_checkpoint(run.run_dir() / "checkpoints");
  ASSERT_FALSE(ckpt.empty());
  EXPECT_GE(load_policy_checkpoint(ckpt, 1).info.counters.updates, 3);
  a0->kill(SIGTERM);
  const auto ast = a0->wait_for_exit(30s);
  ASSERT_TRUE(ast.has_value());
  EXPECT_EQ(exit_code(*ast), 0) << a0->log();
}

// The learner in one network namespace, an actor in another, joined by a veth pair, on cluster.xml with
// unicast peers (tests/learner/multihost_netns_test.sh); skipped where namespaces cannot be created.
TEST(DistributedTraining, MultiHostOverVethWithClusterXml) {
  testing::TempDir dir;
  const auto maps = testing::write_test_maps(dir);
  const std::string cmd = std::string("bash '") + SURVEYOR_TEST_SOURCE_DIR +
                          "/tests/learner/multihost_netns_test.sh' '" + SURVEYOR_TEST_BIN_DIR + "' '" +
                          SURVEYOR_TEST_SOURCE_DIR + "' '" + maps.string() + "' > '" + dir.file("netns.log").string() +
                          "' 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string log = read_file(dir.file("netns.log"));
  if (WIFEXITED(status) && WEXITSTATUS(status) == 77) GTEST_SKIP() << log;
  EXPECT_EQ(exit_code(status), 0) << log;
  EXPECT_NE(log.find("PASS"), std::string::npos) << log;
}

TEST(DistributedTraining, ImitationWarmStartRunsInTheLearnerAndInitFromStartsFromItsWeights) {
  testing::TempDir dir;
  learner::RunConfig config = testing::tiny_run_config(2);
  config.ppo.bc_steps = 64;  // 16 steps on each of the 4 envs
  config.ppo.bc_epochs = 2;
  TestRun run(dir, config);
  auto actor = run.actor(0);
  auto learner = run.learner({"--maps", run.maps().string()});
  const auto done = learner->wait_for_exit(90s);
  ASSERT_TRUE(done.has_value()) << learner->log();
  ASSERT_EQ(exit_code(*done), 0) << learner->log();
  EXPECT_NE(learner->log().find("imitation warm start:"), std::string::npos) << learner->log();
  const LoadedPolicy trained = load_policy_checkpoint(latest_checkpoint(run.run_dir() / "checkpoints"), 1);
  EXPECT_EQ(trained.info.counters.demonstration_steps, 64);
  EXPECT_EQ(trained.info.counters.updates, 2);
  const auto cloned_path = run.run_dir() / "checkpoints" / "imitation.safetensors";
  ASSERT_TRUE(std::filesystem::exists(cloned_path));
  const LoadedPolicy cloned = load_policy_checkpoint(cloned_path, 1);
  // A second run starts from the cloned weights (no imitation of its own): stopped before its first update,
  // its checkpoint holds exactly those weights.
  testing::TempDir second_tmp;
  TestRun second(second_tmp, config, "-init");
  auto init = second.learner({"--init-from", cloned_path.string(), "--stop-after-updates", "0"});
  const auto init_done = init->wait_for_exit(60s);
  ASSERT_TRUE(init_done.has_value()) << init->log();
  ASSERT_EQ(exit_code(*init_done), 0) << init->log();
  EXPECT_EQ(init->log().find("imitation warm start:"), std::string::npos) << init->log();
  const LoadedPolicy started = load_policy_checkpoint(latest_checkpoint(second.run_dir() / "checkpoints"), 1);
  const auto want = cloned.policy->parameters().values();
  const auto got = started.policy->parameters().values();
  ASSERT_EQ(want.size(), got.size());
  EXPECT_TRUE(std::equal(want.begin(), want.end(), got.begin()));
  EXPECT_EQ(started.info.counters.demonstration_steps, 0);
}

TEST(DistributedCli, BadInputFailsNamingTheFileOrField) {
  testing::TempDir dir;
  TestRun run(dir, testing::tiny_run_config(4));
  auto expect_failure = [&](std::unique_ptr<ChildProcess> p, const std::string& needle) {
    const auto st = p->wait_for_exit(30s);
    ASSERT_TRUE(st.has_value()) << p->log();
    EXPECT_EQ(exit_code(*st), 1) << p->log();
    EXPECT_NE(p->log().find(needle), std::string::npos) << needle << "\n" << p->log();
  };
  expect_failure(run.learner({"--num_envs=0"}, "l1.log"), "num_envs");
  expect_failure(run.learner({"--max_policy_lag=oops"}, "l2.log"), "max_policy_lag");
  expect_failure(run.learner({"--config", dir.file("nope.yaml").string()}, "l3.log"), "nope.yaml");
  const auto garbage = dir.write("garbage.safetensors", "this is not a checkpoint");
  expect_failure(run.learner({"--resume-from", garbage.string()}, "l4.log"), "garbage.safetensors");
  expect_failure(run.learner({"--bc_steps=64"}, "l5.log"), "needs --maps");
  expect_failure(run.learner({"--init-from", dir.file("none.safetensors").string()}, "l6.log"), "none.safetensors");
  expect_failure(run.learner({"--resume-from", garbage.string(), "--init-from", garbage.string()}, "l7.log"),
                 "exclude each other");
  expect_failure(run.learner({"--bc_steps=64", "--maps", dir.file("missing.mapset").string()}, "l8.log"),
                 "missing.mapset");
  expect_failure(
      std::make_unique<ChildProcess>(std::vector<std::string>{testing::bin("surveyor-actor"), "--run", run.run(),
                                                              "--maps", dir.file("missing.mapset").string()},
                                     dir.file("a1.log")),
      "missing.mapset");
  expect_failure(run.actor(0, {"--actor_threads=0"}), "actor_threads");
}

}  // namespace
}  // namespace surveyor::learner
