#pragma once
// Shared pieces of the distributed learner/actor tests: a tiny run config written to a file, a map-set file
// of small test rooms, the real executables started as child processes, and a watcher of the run's
// LearnerStatus and ActorStatus topics (the test joins the run's DDS partition as a monitor would).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/maps/map_set.hpp"
#include "common/wire/topics.hpp"
#include "learner/distributed_config.hpp"
#include "tests/support/process.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/test_maps.hpp"

namespace surveyor::testing {

// A private run name per test (and per test process).
inline std::string private_run() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->test_suite_name()) + "." + info->name() + "-" + std::to_string(::getpid());
}

// Batch = num_envs * num_steps = 4 * 8 = 32 transitions; each actor sends 2 envs x 8 steps = 16.
inline learner::RunConfig tiny_run_config(int updates) {
  learner::RunConfig c;
  c.ppo.obs_window = 64;
  c.ppo.obs_output = 64;
  c.ppo.num_envs = 4;
  c.ppo.num_steps = 8;
  c.ppo.num_minibatches = 2;
  c.ppo.update_epochs = 1;
  c.ppo.total_env_steps = static_cast<std::int64_t>(updates) * 32;
  c.ppo.threads = 1;
  c.ppo.max_steps = 40;
  c.ppo.seed = 5;
  c.ppo.checkpoint_every = 0;
  c.ppo.log_every_seconds = 0.0;
  c.dist.actor_envs = 2;
  c.dist.max_policy_lag = 8;
  c.dist.heartbeat_seconds = 0.2;
  c.dist.actor_timeout_seconds = 2.0;
  c.dist.learner_timeout_seconds = 3.0;
  c.dist.status_seconds = 0.2;
  return c;
}

inline std::filesystem::path write_test_maps(const TempDir& dir) {
  maps::MapSet set;
  set.source = "tests: empty rooms";
  set.maps = {empty_room(18, 12), empty_room(10, 25)};
  auto path = dir.file("rooms.mapset");
  maps::write_map_set(path, set);
  return path;
}

inline std::string bin(const char* name) { return std::string(SURVEYOR_TEST_BIN_DIR) + "/" + name; }

// A run's files and processes.
class TestRun {
 public:
  // `suffix` tells apart several runs of one test (without it they would share the test's partition).
  TestRun(const TempDir& dir, learner::RunConfig config, const std::string& suffix = "")
      : dir_(dir), run_(private_run() + suffix), config_(std::move(config)) {
    config_file_ = dir.file("run.json");
    learner::save_run_config(config_file_, config_);
    maps_ = write_test_maps(dir);
  }
  [[nodiscard]] const std::string& run() const { return run_; }
  [[nodiscard]] std::filesystem::path run_dir() const { return dir_.file("run"); }
  [[nodiscard]] const learner::RunConfig& config() const { return config_; }
  [[nodiscard]] const std::filesystem::path& maps() const { return maps_; }

  std::unique_ptr<ChildProcess> learner(const std::vector<std::string>& extra = {},
                                        const std::string& log = "learner.log") const {
    std::vector<std::string> argv{bin("surveyor-learner"), "--run", run_, "--run-dir", run_dir().string(), "--config",
                                  config_file_.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<ChildProcess>(argv, dir_.file(log));
  }
  std::unique_ptr<ChildProcess> actor(int index, std::vector<std::string> extra = {}) const {
    std::vector<std::string> argv{bin("surveyor-actor"),
                                  "--run",
                                  run_,
                                  "--maps",
                                  maps_.string(),
                                  "--config",
                                  config_file_.string(),
                                  "--id",
                                  "actor-" + std::to_string(index),
                                  "--index",
                                  std::to_string(index)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<ChildProcess>(argv, dir_.file("actor-" + std::to_string(index) + ".log"));
  }

 private:
  const TempDir& dir_;
  std::string run_;
  learner::RunConfig config_;
  std::filesystem::path config_file_;
  std::filesystem::path maps_;
};

// Follows a run's status topics from the test process.
class StatusWatcher {
 public:
  explicit StatusWatcher(const std::string& run)
      : scope_(participant_, run), learner_(scope_, dds::status_qos()), actors_(scope_, dds::status_qos()) {}

  // Polls until `holds(latest learner status)` or the timeout; the last status seen is in latest().
  bool wait_until(const std::function<bool(const wire::LearnerStatus&)>& holds, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      poll();
      if (seen_ && holds(latest_)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  bool wait_for_actor(const std::function<bool(const wire::ActorStatus&)>& holds, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      poll();
      for (const auto& [id, s] : actor_status_) {
        if (holds(s)) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  void poll() {
    for (auto& s : learner_.take_all()) {
      latest_ = s;
      seen_ = true;
    }
    for (auto& s : actors_.take_all()) actor_status_[s.actor_id] = s;
  }
  [[nodiscard]] const wire::LearnerStatus& latest() const { return latest_; }
  [[nodiscard]] bool seen() const { return seen_; }

 private:
  dds::Participant participant_;
  dds::RunScope scope_;
  dds::Reader<wire::LearnerStatusTopic> learner_;
  dds::Reader<wire::ActorStatusTopic> actors_;
  wire::LearnerStatus latest_;
  bool seen_ = false;
  std::map<std::string, wire::ActorStatus> actor_status_;
};

}  // namespace surveyor::testing
