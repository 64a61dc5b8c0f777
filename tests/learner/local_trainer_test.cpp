// The one-process trainer end to end: a seeded run repeats bit for bit, and a run stopped at a
// checkpoint and resumed ends with exactly the weights, optimiser state and counters of an
// uninterrupted run.
#include "learner/local_trainer.hpp"

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/util/atomic_file.hpp"
#include "learner/checkpoint.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::learner {
namespace {

LocalTrainOptions options_for(const std::filesystem::path& dir) {
  LocalTrainOptions o;
  o.config.obs_window = 64;
  o.config.obs_output = 64;
  o.config.num_envs = 3;
  o.config.num_steps = 16;
  o.config.num_minibatches = 2;
  o.config.update_epochs = 2;
  o.config.total_env_steps = 6 * 3 * 16;  // 6 updates
  o.config.threads = 1;
  o.config.max_steps = 40;  // short episodes, so episodes end and restart inside the run
  o.config.seed = 3;
  o.config.checkpoint_every = 0;
  o.config.log_every_seconds = 1e9;
  o.maps = {testing::empty_room(18, 12), testing::empty_room(10, 25)};
  o.maps_label = "test rooms";
  o.run_dir = dir;
  return o;
}

std::vector<std::string> metric_lines(const std::filesystem::path& run_dir) {
  std::ifstream in(run_dir / "metrics.jsonl");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct Final {
  std::vector<float> weights, m, v;
  std::int64_t adam_steps = 0;
  TrainingCounters counters;
};

Final final_state(const std::filesystem::path& checkpoint) {
  LoadedPolicy p = load_policy_checkpoint(checkpoint, 1);
  Final f;
  const auto w = p.policy->parameters().values();
  f.weights.assign(w.begin(), w.end());
  f.m.assign(p.optimizer->m().begin(), p.optimizer->m().end());
  f.v.assign(p.optimizer->v().begin(), p.optimizer->v().end());
  f.adam_steps = p.optimizer->steps();
  f.counters = p.info.counters;
  return f;
}

void expect_same(const Final& a, const Final& b) {
  EXPECT_TRUE(a.weights == b.weights);
  EXPECT_TRUE(a.m == b.m);
  EXPECT_TRUE(a.v == b.v);
  EXPECT_EQ(a.adam_steps, b.adam_steps);
  EXPECT_EQ(a.counters.updates, b.counters.updates);
  EXPECT_EQ(a.counters.env_steps, b.counters.env_steps);
  EXPECT_EQ(a.counters.policy_version, b.counters.policy_version);
  EXPECT_EQ(a.counters.chunk_sequence, b.counters.chunk_sequence);
  EXPECT_EQ(a.counters.sampling_rng, b.counters.sampling_rng);
  EXPECT_EQ(a.counters.shuffle_rng, b.counters.shuffle_rng);
  EXPECT_EQ(a.counters.envs.rng_state, b.counters.envs.rng_state);
  ASSERT_EQ(a.counters.envs.envs.size(), b.counters.envs.envs.size());
  for (std::size_t i = 0; i < a.counters.envs.envs.size(); ++i) {
    EXPECT_EQ(a.counters.envs.envs[i].map_index, b.counters.envs.envs[i].map_index);
    EXPECT_EQ(a.counters.envs.envs[i].start_cell, b.counters.envs.envs[i].start_cell);
    EXPECT_EQ(a.counters.envs.envs[i].actions, b.counters.envs.envs[i].actions);
  }
}

TEST(LocalTrainer, SeededRunIsBitIdenticalWhenRepeated) {
  testing::TempDir dir;
  const LocalTrainResult a = train_local(options_for(dir.file("a")));
  const LocalTrainResult b = train_local(options_for(dir.file("b")));
  EXPECT_EQ(a.updates, 6);
  EXPECT_EQ(a.env_steps, 6 * 3 * 16);
  expect_same(final_state(a.final_checkpoint), final_state(b.final_checkpoint));
  // The metrics agree too, but for the wall-clock speed.
  auto strip_sps = [](std::vector<std::string> lines) {
    for (auto& l : lines) {
      const auto at = l.find("\"charts/SPS\":");
      l.erase(at, l.find(',', at) - at);
    }
    return lines;
  };
  const auto la = strip_sps(metric_lines(dir.file("a")));
  EXPECT_EQ(la.size(), 6U);
  EXPECT_EQ(la, strip_sps(metric_lines(dir.file("b"))));
  // Something did train: the weights moved from their initialisation.
  const Final f = final_state(a.final_checkpoint);
  auto fresh = make_policy(options_for(dir.file("c")).config, 1);
  const auto w0 = fresh->parameters().values();
  EXPECT_FALSE(std::equal(w0.begin(), w0.end(), f.weights.begin()));
}

TEST(LocalTrainer, ResumeEqualsUninterruptedTraining) {
  testing::TempDir dir;
  const LocalTrainResult whole = train_local(options_for(dir.file("whole")));

  LocalTrainOptions first = options_for(dir.file("split"));
  first.stop_after_updates = 4;
  const LocalTrainResult part = train_local(first);
  EXPECT_EQ(part.updates, 4);
  // The interrupted run's envs are mid-episode (40-step limit, 16 steps per update): the checkpoint
  // must carry them.
  const Final mid = final_state(part.final_checkpoint);
  EXPECT_TRUE(std::any_of(mid.counters.envs.envs.begin(), mid.counters.envs.envs.end(),
                          [](const rl::EnvSnapshot& e) { return !e.actions.empty(); }));

  LocalTrainOptions second = options_for(dir.file("split"));
  const auto resume_from = dir.file("update4.safetensors");
  std::filesystem::copy_file(part.final_checkpoint, resume_from);
  second.resume_from = resume_from;
  const LocalTrainResult rest = train_local(second);
  EXPECT_EQ(rest.updates, 6);
  expect_same(final_state(whole.final_checkpoint), final_state(rest.final_checkpoint));
}

// A stop request in the middle of an update (Ctrl-C) abandons it and saves the state of the last whole update,
// before the abandoned update's rollout was collected: resuming from it ends exactly as an uninterrupted run.
// A stop before the first update saves the untouched start.
TEST(LocalTrainer, StoppedMidUpdateThenResumedEqualsUninterruptedTraining) {
  testing::TempDir dir;
  const LocalTrainResult whole = train_local(options_for(dir.file("whole")));

  LocalTrainOptions first = options_for(dir.file("split"));
  int asked = 0;
  // Asked once before each update and before each of its 2 x 2 minibatches: update 1 is calls 1-5, update 2
  // starts at call 6, and call 8 is inside it (its second minibatch).
  first.stop = [&] { return ++asked == 8; };
  const LocalTrainResult part = train_local(first);
  EXPECT_TRUE(part.stopped);
  EXPECT_EQ(part.updates, 1);
  EXPECT_EQ(asked, 8);
  const Final mid = final_state(part.final_checkpoint);
  EXPECT_EQ(mid.counters.updates, 1);
  EXPECT_EQ(mid.counters.env_steps, 3 * 16);  // the abandoned update's rollout is not counted: it is re-collected

  LocalTrainOptions second = options_for(dir.file("split"));
  const auto resume_from = dir.file("stopped.safetensors");
  std::filesystem::copy_file(part.final_checkpoint, resume_from);
  second.resume_from = resume_from;
  const LocalTrainResult rest = train_local(second);
  EXPECT_FALSE(rest.stopped);
  EXPECT_EQ(rest.updates, 6);
  expect_same(final_state(whole.final_checkpoint), final_state(rest.final_checkpoint));

  LocalTrainOptions at_once = options_for(dir.file("at_once"));
  at_once.stop = [] { return true; };
  const LocalTrainResult none = train_local(at_once);
  EXPECT_TRUE(none.stopped);
  EXPECT_EQ(none.updates, 0);
  EXPECT_EQ(final_state(none.final_checkpoint).counters.env_steps, 0);
}

// A policy warm-started from a one-channel one computes the same outputs on the two-channel image (the new
// channel's first-layer weights are zero), whatever that channel holds; other shape changes are refused.
TEST(LocalTrainer, WarmStartOntoAGlobalChannelKeepsTheOutputs) {
  PpoConfig one;
  one.obs_window = 64;
  one.obs_output = 64;
  one.seed = 5;
  PpoConfig two = one;
  two.obs_global_window = 128;
  two.seed = 6;
  auto source = make_policy(one, 1);
  auto target = make_policy(two, 1);
  warm_start_policy(*target, *source);
  std::vector<std::uint8_t> local(64 * 64), both(2 * 64 * 64);
  std::uint32_t state = 12345;
  for (std::size_t p = 0; p < local.size(); ++p) {
    state = state * 1664525U + 1013904223U;
    local[p] = static_cast<std::uint8_t>(15 * ((state >> 16) % 3));
    both[2 * p] = local[p];
    both[2 * p + 1] = static_cast<std::uint8_t>((state >> 8) % 31);
  }
  const auto a = source->forward(local, 1);
  const std::vector<float> expected(a.begin(), a.end());
  const auto b = target->forward(both, 1);
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(b[k], expected[k], 1e-4F) << k;

  PpoConfig other = one;
  other.obs_output = 48;
  other.obs_window = 48;
  auto mismatched = make_policy(other, 1);
  try {
    warm_start_policy(*mismatched, *source);
    FAIL() << "a policy of another input size was warm-started";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fc.weight"), std::string::npos) << e.what();
  }
}

TEST(LocalTrainer, ResumeRefusesAnExportWithoutOptimiserState) {
  testing::TempDir dir;
  LocalTrainOptions o = options_for(dir.file("run"));
  auto policy = make_policy(o.config, 1);
  const auto exported = dir.file("export.safetensors");
  save_policy_checkpoint(exported, *policy, nullptr, PolicyCheckpoint{o.config, {}, "x", {}});
  o.resume_from = exported;
  try {
    (void)train_local(o);
    FAIL() << "resumed from a file without optimiser state";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no optimiser state"), std::string::npos) << e.what();
  }
}

TEST(LocalTrainer, LoadNamesTheFileAndTheBadMetadata) {
  testing::TempDir dir;
  const PpoConfig config = options_for(dir.file("x")).config;
  auto policy = make_policy(config, 1);
  const auto path = dir.file("bad.safetensors");
  PolicyCheckpoint info{config, {}, "x", {}};
  info.counters.envs.envs.push_back(rl::EnvSnapshot{0, 0, {}});
  save_policy_checkpoint(path, *policy, nullptr, info);
  // Damage the counters JSON in place (same length, so the file stays a valid safetensors file).
  std::string bytes = read_file(path);
  const auto at = bytes.find("\\\"chunk_sequence\\\"");
  ASSERT_NE(at, std::string::npos);
  bytes.replace(at + 2, 5, "chunX");
  write_file_atomically(path, bytes);
  try {
    (void)load_policy_checkpoint(path, 1);
    FAIL() << "loaded damaged counters";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("malformed PPO metadata"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace surveyor::learner
