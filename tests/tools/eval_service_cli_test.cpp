// `surveyor eval --planner frontier+pred | frontier+prior --predictor-service` end to end with the real
// surveyor-predictor on loopback DDS: the same episodes as with the local copy of the network, the fallback to planning
// without prediction (a line and the counts in the JSON) when no service answers, and the bad flag combinations.
#include <unistd.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/util/atomic_file.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/process.hpp"

namespace surveyor {
namespace {

using testing::expect_cli_failure;
using testing::run_surveyor;
using testing::TempDir;

std::string shipped_predictor() {
  return std::string(SURVEYOR_TEST_SOURCE_DIR) + "/deploy/models/predictor_d1.safetensors";
}

std::string private_run() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::string(info->name()) + "-" + std::to_string(::getpid());
}

std::string make_d1_set(const TempDir& dir, int count) {
  std::string set = dir.file("d1.maps").string();
  EXPECT_EQ(
      run_surveyor(dir, fmt::format("maps generate --kind d1 --count {} --seed 1000 --out {}", count, set)).exit_code,
      0);
  return set;
}

// The paper's D1 δs (the checkpoint's, 0 / 0.85, end most episodes at step 0 at 85%: nothing to compare).
const std::string kDeltas = " --delta-free 0.93 --delta-obstacle 0.95";
// Near them, δs whose thresholds lie half-way between two of the reply's probability steps (k / 255):
// free at p <= 4.5 / 255 (δ_free = 246 / 255), obstacle at p >= 248.5 / 255 (δ_obstacle = 242 / 255). The
// service rounds p to the nearest step, which then falls on the same side of such a threshold as p itself,
// so these decide every cell as the local network does, whatever the checkpoint.
const std::string kHalfStepDeltas = " --delta-free 0.96470588235294118 --delta-obstacle 0.94901960784313725";

// `planner` (frontier+pred or frontier+prior) through the service on two threads walks the episodes the local
// copy of the network walks on one.
void expect_service_episodes_match_local(const std::string& planner) {
  TempDir dir;
  const std::string set = make_d1_set(dir, 3);
  const std::string run = private_run();
  testing::ChildProcess service({std::string(SURVEYOR_TEST_BIN_DIR) + "/surveyor-predictor", "--checkpoint",
                                 shipped_predictor(), "--run", run, "--stats-seconds", "0"},
                                dir.file("service.log"));
  const std::string local = dir.file("local.json").string();
  const std::string remote = dir.file("service.json").string();
  auto r = run_surveyor(dir, "eval --maps " + set + " --planner " + planner + " --predictor " + shipped_predictor() +
                                 kHalfStepDeltas + " --target 0.85 --threads 1 --json " + local);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_surveyor(dir, "eval --maps " + set + " --planner " + planner + " --predictor-service --run " + run +
                            kHalfStepDeltas + " --predictor-timeout-ms 20000 --target 0.85 --threads 2 --json " +
                            remote);
  ASSERT_EQ(r.exit_code, 0) << r.output << "\n" << service.log();
  EXPECT_NE(r.output.find("predictor service (run '" + run + "')"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("; 0 of "), std::string::npos) << r.output;  // no step without prediction
  const auto a = nlohmann::json::parse(read_file(local));
  const auto b = nlohmann::json::parse(read_file(remote));
  EXPECT_EQ(b.at("planner").get<std::string>(), planner + "-service");
  ASSERT_EQ(a.at("episodes").size(), b.at("episodes").size());
  std::int64_t steps = 0;
  for (std::size_t i = 0; i < a.at("episodes").size(); ++i) {
    const auto& ea = a.at("episodes")[i];
    const auto& eb = b.at("episodes")[i];
    for (const char* field : {"map_id", "steps", "success", "path", "final_exposure", "final_observed_exposure",
                              "predictions", "map", "fallback_moves"}) {
      EXPECT_EQ(ea.at(field), eb.at(field)) << "episode " << i << " field " << field;
    }
    steps += ea.at("steps").get<std::int64_t>();
  }
  ASSERT_GT(steps, 0);
  const auto& s = b.at("predictor_service");
  EXPECT_EQ(s.at("run").get<std::string>(), run);
  EXPECT_EQ(s.at("timeouts").get<int>(), 0);
  EXPECT_EQ(s.at("errors").get<int>(), 0);
  EXPECT_EQ(s.at("fallback_steps").get<int>(), 0);
  EXPECT_EQ(s.at("moves").get<std::int64_t>(), steps);
  EXPECT_EQ(s.at("answered").get<int>(), s.at("requests").get<int>());
  // One request per predictor run of the episodes (and one for the exposure after each reset).
  std::int64_t predictions = 0;
  for (const auto& e : b.at("episodes")) predictions += e.at("predictions").get<std::int64_t>();
  EXPECT_EQ(s.at("requests").get<std::int64_t>(), predictions);
  EXPECT_EQ(s.at("min_model_version").get<int>(), 1);
  EXPECT_EQ(s.at("max_model_version").get<int>(), 1);
}

TEST(EvalPredictorService, FrontierPlusPredGivesTheSameEpisodesAsTheLocalModelOnTwoThreads) {
  expect_service_episodes_match_local("frontier+pred");
}

TEST(EvalPredictorService, FrontierPlusPriorGivesTheSameEpisodesAsTheLocalModelOnTwoThreads) {
  expect_service_episodes_match_local("frontier+prior");
}

TEST(EvalPredictorService, WithoutAServicePlansWithoutPredictionAndSaysSo) {
  TempDir dir;
  const std::string set = make_d1_set(dir, 1);
  const std::string json = dir.file("down.json").string();
  const std::string base = dir.file("frontier.json").string();
  auto r = run_surveyor(dir, "eval --maps " + set + " --planner frontier+pred --predictor-service --run " +
                                 private_run() + kDeltas + " --predictor-timeout-ms 200 --target 0.85 --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("planning WITHOUT prediction until it answers"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no surveyor-predictor in run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("steps planned WITHOUT prediction"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read_file(json));
  const auto& s = j.at("predictor_service");
  EXPECT_GE(s.at("requests").get<int>(), 1);
  EXPECT_EQ(s.at("answered").get<int>(), 0);
  EXPECT_EQ(s.at("timeouts").get<int>(), s.at("requests").get<int>());
  const auto& e = j.at("episodes")[0];
  EXPECT_GT(e.at("steps").get<int>(), 0);
  EXPECT_EQ(s.at("moves").get<int>(), e.at("steps").get<int>());
  EXPECT_EQ(s.at("fallback_steps").get<int>(), e.at("steps").get<int>());
  EXPECT_EQ(e.at("predictions").get<int>(), 0);
  // Without prediction frontier+pred is the plain cost-utility planner: the same walk.
  r = run_surveyor(dir, "eval --maps " + set + " --planner frontier --target 0.85 --json " + base);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto frontier = nlohmann::json::parse(read_file(base));
  const auto& f = frontier.at("episodes")[0];
  EXPECT_EQ(e.at("path"), f.at("path"));
  EXPECT_EQ(e.at("final_exposure"), f.at("final_exposure"));
}

TEST(EvalPredictorService, BadFlagCombinationsExitOneNamingTheFlags) {
  TempDir dir;
  const std::string set = make_d1_set(dir, 1);
  const std::string eval = "eval --maps " + set + " ";
  expect_cli_failure(
      dir, eval + "--planner frontier+pred --predictor " + shipped_predictor() + " --predictor-service" + kDeltas,
      "--predictor and --predictor-service exclude each other");
  expect_cli_failure(dir, eval + "--planner frontier --predictor-service" + kDeltas, "--predictor-service");
  expect_cli_failure(dir, eval + "--planner ppo --predictor-service", "not 'ppo'");
  expect_cli_failure(dir, eval + "--planner frontier+pred --predictor-service",
                     "needs --delta-free and --delta-obstacle");
  expect_cli_failure(dir, eval + "--planner frontier+pred --predictor-service --delta-free 0.9",
                     "needs --delta-free and --delta-obstacle");
  expect_cli_failure(dir, eval + "--planner frontier+pred --predictor-service --predictor-timeout-ms 0" + kDeltas,
                     "--predictor-timeout-ms 0");
  expect_cli_failure(dir, eval + "--planner frontier+pred --predictor-service --run 'bad run'" + kDeltas, "bad run");
  expect_cli_failure(dir, eval + "--planner frontier+pred --predictor " + shipped_predictor() + " --run x",
                     "--run apply to --predictor-service");
  expect_cli_failure(dir, eval + "--planner frontier --predictor-timeout-ms 50", "--predictor-timeout-ms");
}

}  // namespace
}  // namespace surveyor
