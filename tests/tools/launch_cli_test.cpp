// surveyor launch and surveyor monitor end to end on loopback: a short run to completion with a live
// monitor, a SIGKILLed actor restarted, and SIGTERM stopping every process with no orphans; with --predictor
// a surveyor-predictor that answers in the run, is restarted when killed and stops with the rest.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "learner/checkpoint.hpp"
#include "learner/distributed_learner.hpp"
#include "predictor_service/predictor_client.hpp"
#include "tests/learner/distributed_test_support.hpp"
#include "tests/predictor_service/service_test_support.hpp"

namespace surveyor::tools {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::exit_code;

// Pids of live processes whose command line mentions `needle` (the run name is unique per test).
std::vector<pid_t> processes_mentioning(const std::string& needle) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ifstream stat_in(e.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(stat_in)), std::istreambuf_iterator<char>());
    if (stat.find(") Z ") != std::string::npos) continue;  // a zombie is not running
    if (cmdline.find(needle) != std::string::npos) out.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return out;
}

bool wait_for_file_text(const std::filesystem::path& file, const std::string& text, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(file) && read_file(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(100ms);
  }
  return false;
}

struct LaunchRun {
  testing::TempDir dir;
  std::string run = testing::private_run();
  std::filesystem::path config = dir.file("run.json");
  std::filesystem::path maps;
  explicit LaunchRun(int updates) {
    learner::RunConfig c = testing::tiny_run_config(updates);
    c.dist.actor_envs = 0;  // launch splits num_envs over the actors
    learner::save_run_config(config, c);
    maps = testing::write_test_maps(dir);
  }
  std::unique_ptr<ChildProcess> launch(int actors, const std::string& log = "launch.log",
                                       const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{testing::bin("surveyor"),
                                  "launch",
                                  "--actors",
                                  std::to_string(actors),
                                  "--run",
                                  run,
                                  "--run-dir",
                                  dir.file("run").string(),
                                  "--config",
                                  config.string(),
                                  "--maps",
                                  maps.string(),
                                  "--progress-every",
                                  "0.5"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<ChildProcess>(argv, dir.file(log));
  }
  // The run's process logs (learner, actors, predictor), for a failure message: the temporary folder is gone
  // once the test ends.
  [[nodiscard]] std::string process_logs() const {
    std::string out;
    const std::filesystem::path logs = dir.file("run") / "logs";
    if (!std::filesystem::exists(logs)) return "\n(no process logs)";
    for (const auto& e : std::filesystem::directory_iterator(logs))
      out += "\n--- " + e.path().filename().string() + " ---\n" + read_file(e.path());
    return out;
  }
};

TEST(Launch, TrainsToTheBudgetWithALiveMonitorAndOneLogPerProcess) {
  LaunchRun r(6);
  auto monitor = std::make_unique<ChildProcess>(
      std::vector<std::string>{testing::bin("surveyor"), "monitor", "--run", r.run, "--timeout", "90", "--json",
                               r.dir.file("monitor.jsonl").string()},
      r.dir.file("monitor.log"));
  auto launch = r.launch(2);
  const auto st = launch->wait_for_exit(120s);
  ASSERT_TRUE(st.has_value()) << launch->log() << r.process_logs();
  EXPECT_EQ(exit_code(*st), 0) << launch->log() << r.process_logs();
  const auto ckpt = learner::latest_checkpoint(r.dir.file("run") / "checkpoints");
  ASSERT_FALSE(ckpt.empty()) << launch->log();
  EXPECT_EQ(learner::load_policy_checkpoint(ckpt, 1).info.counters.updates, 6);
  for (const char* log : {"learner.log", "actor-0.log", "actor-1.log"}) {
    EXPECT_TRUE(std::filesystem::exists(r.dir.file("run") / "logs" / log)) << log;
  }
  EXPECT_NE(launch->log().find("update 6/6"), std::string::npos) << launch->log();
  // The monitor saw the updates, wrote JSON lines, and exited by itself when training finished.
  const auto mst = monitor->wait_for_exit(30s);
  ASSERT_TRUE(mst.has_value()) << monitor->log();
  EXPECT_EQ(exit_code(*mst), 0) << monitor->log();
  EXPECT_NE(monitor->log().find("update 6/6"), std::string::npos) << monitor->log();
  EXPECT_NE(monitor->log().find("actors "), std::string::npos) << monitor->log();
  EXPECT_TRUE(std::filesystem::exists(r.dir.file("monitor.jsonl")));
  EXPECT_TRUE(processes_mentioning(r.run).empty());
}

TEST(Launch, RestartsAKilledActorAndLeavesNoOrphansOnSigterm) {
  LaunchRun r(100000);
  auto launch = r.launch(2);
  const auto learner_log = r.dir.file("run") / "logs" / "learner.log";
  ASSERT_TRUE(wait_for_file_text(learner_log, "[learner] update 3/", 90s)) << launch->log();
  // Three processes of this run besides the launcher: the learner and two actors.
  std::vector<pid_t> actor1;
  for (pid_t p : processes_mentioning(r.run)) {
    std::ifstream in("/proc/" + std::to_string(p) + "/cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmdline.find("surveyor-actor") != std::string::npos && cmdline.find("actor-1") != std::string::npos)
      actor1.push_back(p);
  }
  ASSERT_EQ(actor1.size(), 1U) << launch->log();
  ::kill(actor1[0], SIGKILL);
  ASSERT_TRUE(wait_for_file_text(r.dir.file("launch.log"), "restarted actor-1", 30s)) << launch->log();

  launch->kill(SIGTERM);
  const auto st = launch->wait_for_exit(60s);
  ASSERT_TRUE(st.has_value()) << launch->log();
  EXPECT_EQ(exit_code(*st), 0) << launch->log();
  EXPECT_TRUE(processes_mentioning(r.run).empty()) << launch->log();
  // The learner checkpointed on its way out.
  EXPECT_FALSE(learner::latest_checkpoint(r.dir.file("run") / "checkpoints").empty());
}

// `surveyor train --local` on SIGTERM: stops within a minibatch, saves latest.safetensors, says how to resume and
// exits 0; the resume continues from the saved update. (With the frontier action prior, so the CLI path of
// the prior runs too.)
TEST(TrainLocal, SigtermSavesTheRunAndTheResumeContinuesIt) {
  testing::TempDir dir;
  const std::filesystem::path maps = testing::write_test_maps(dir);
  const std::filesystem::path run = dir.file("run");
  // surveyor train --local on the test maps into `run`, then `extra`.
  auto train_argv = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> argv{
        testing::bin("surveyor"), "train", "--local", "--maps", maps.string(), "--run-dir", run.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  };
  const std::vector<std::string> argv =
      train_argv({"--total_env_steps=100000000", "--log_every_seconds=0", "--obs_window=64", "--obs_output=64",
                  "--num_envs=2", "--num_steps=16", "--threads=1", "--max_steps=40", "--frontier_prior=5"});
  auto train = std::make_unique<ChildProcess>(argv, dir.file("train.log"));
  ASSERT_TRUE(wait_for_file_text(dir.file("train.log"), "update 3/", 60s)) << train->log();
  train->kill(SIGTERM);
  const auto st = train->wait_for_exit(30s);
  ASSERT_TRUE(st.has_value()) << train->log();
  EXPECT_EQ(exit_code(*st), 0) << train->log();
  EXPECT_NE(train->log().find("stopped by a signal"), std::string::npos) << train->log();
  const std::filesystem::path latest = run / "checkpoints" / "latest.safetensors";
  const learner::LoadedPolicy saved = learner::load_policy_checkpoint(latest, 1);
  EXPECT_GE(saved.info.counters.updates, 3);
  EXPECT_EQ(saved.info.config.frontier_prior, 5.0F);

  const std::vector<std::string> resume = train_argv(
      {"--resume", latest.string(), "--total_env_steps=" + std::to_string((saved.info.counters.updates + 2) * 32)});
  auto more = std::make_unique<ChildProcess>(resume, dir.file("resume.log"));
  const auto rst = more->wait_for_exit(60s);
  ASSERT_TRUE(rst.has_value()) << more->log();
  EXPECT_EQ(exit_code(*rst), 0) << more->log();
  EXPECT_EQ(learner::load_policy_checkpoint(latest, 1).info.counters.updates, saved.info.counters.updates + 2);
}

TEST(Launch, ChildrenDieWithASigkilledLauncher) {
  LaunchRun r(100000);
  auto launch = r.launch(1);
  ASSERT_TRUE(wait_for_file_text(r.dir.file("run") / "logs" / "learner.log", "[learner] update 1/", 90s))
      << launch->log();
  launch->kill(SIGKILL);  // no chance to clean up: PR_SET_PDEATHSIG does it
  ASSERT_TRUE(launch->wait_for_exit(10s).has_value());
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!processes_mentioning(r.run).empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(100ms);
  EXPECT_TRUE(processes_mentioning(r.run).empty());
}

// Pids of this run's surveyor-predictor processes.
std::vector<pid_t> predictor_processes(const std::string& run) {
  std::vector<pid_t> out;
  for (pid_t p : processes_mentioning(run)) {
    std::ifstream in("/proc/" + std::to_string(p) + "/cmdline");
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmdline.find("surveyor-predictor") != std::string::npos) out.push_back(p);
  }
  return out;
}

// A client of the run gets an answer within `timeout` (each try waits up to 2 s).
bool predictor_answers(const std::string& run, std::chrono::seconds timeout) {
  predictor_service::PredictorClient client({.run = run, .timeout = 2000ms});
  const std::vector<std::uint8_t> cells = testing::random_cells(16, 16, 3);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (client.try_predict(cells, 16, 16)) return true;
  }
  return false;
}

TEST(Launch, WithAPredictorServesItInTheRunRestartsItAndStopsIt) {
  LaunchRun r(100000);
  const auto model = r.dir.file("predictor.safetensors");
  testing::write_tiny_predictor(model, 5);
  auto launch = r.launch(1, "launch.log", {"--predictor", model.string()});
  const auto log = r.dir.file("run") / "logs" / "predictor.log";
  ASSERT_TRUE(wait_for_file_text(log, "predictor: serving", 60s)) << launch->log();
  EXPECT_TRUE(predictor_answers(r.run, 30s)) << launch->log();
  const auto pids = predictor_processes(r.run);
  ASSERT_EQ(pids.size(), 1U) << launch->log();
  ::kill(pids[0], SIGKILL);
  ASSERT_TRUE(wait_for_file_text(r.dir.file("launch.log"), "restarted predictor", 30s)) << launch->log();
  EXPECT_TRUE(predictor_answers(r.run, 30s)) << launch->log();

  launch->kill(SIGTERM);
  const auto st = launch->wait_for_exit(60s);
  ASSERT_TRUE(st.has_value()) << launch->log();
  EXPECT_EQ(exit_code(*st), 0) << launch->log();
  EXPECT_TRUE(processes_mentioning(r.run).empty()) << launch->log();
  EXPECT_NE(read_file(log).find("predictor: stopping"), std::string::npos) << read_file(log);
}

TEST(Launch, BadInputFailsNamingTheFileOrOption) {
  LaunchRun r(4);
  testing::TempDir& dir = r.dir;
  auto fails_with = [&](std::vector<std::string> args, const std::string& needle) {
    args.insert(args.begin(), testing::bin("surveyor"));
    ChildProcess p(args, dir.file("bad.log"));
    const auto st = p.wait_for_exit(30s);
    ASSERT_TRUE(st.has_value());
    EXPECT_EQ(exit_code(*st), 1) << p.log();
    EXPECT_NE(p.log().find(needle), std::string::npos) << needle << "\n" << p.log();
  };
  fails_with({"launch", "--actors", "0", "--run-dir", dir.file("x").string()}, "--actors");
  fails_with({"launch", "--maps", dir.file("missing.mapset").string(), "--run-dir", dir.file("x").string()},
             "missing.mapset");
  fails_with({"launch", "--config", dir.file("missing.yaml").string(), "--run-dir", dir.file("x").string()},
             "missing.yaml");
  fails_with({"launch", "--num_steps=0", "--run-dir", dir.file("x").string()}, "num_steps");
  fails_with({"launch", "--run", "bad*name", "--run-dir", dir.file("x").string()}, "bad*name");
  fails_with({"launch", "--init-from", dir.file("none.safetensors").string(), "--run-dir", dir.file("x").string()},
             "none.safetensors");
  fails_with({"launch", "--predictor", dir.file("nopred.safetensors").string(), "--run-dir", dir.file("x").string()},
             "nopred.safetensors");
  fails_with({"monitor", "--run", r.run, "--timeout", "1"}, "no learner status");
}

}  // namespace
}  // namespace surveyor::tools
