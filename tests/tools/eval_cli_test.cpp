// The real `surveyor eval`, `tune-frontier` and `train` binaries end to end on tiny inputs, and every
// bad input exits 1 with a message naming the file or the option.
#include <filesystem>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/util/atomic_file.hpp"
#include "tests/support/cli.hpp"

namespace surveyor {
namespace {

using testing::expect_cli_failure;
using testing::run_surveyor;
using testing::TempDir;

std::string make_set(const TempDir& dir, int count) {
  std::string set = dir.file("d2.maps").string();
  EXPECT_EQ(run_surveyor(dir, "maps generate --kind d2 --count " + std::to_string(count) + " --seed 1000 --out " + set)
                .exit_code,
            0);
  return set;
}

TEST(EvalCli, RunsPlannersWritesJsonAndPathsAndCompares) {
  TempDir dir;
  const std::string set = make_set(dir, 3);
  for (const std::string planner : {"frontier", "nearest"}) {
    const std::string args = fmt::format("eval --maps {} --planner {} --target 0.85 --json {} --paths {}", set, planner,
                                         dir.file(planner + ".json").string(), dir.file("paths").string());
    const auto r = run_surveyor(dir, args);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("success"), std::string::npos);
  }
  const auto j = nlohmann::json::parse(read_file(dir.file("frontier.json")));
  EXPECT_EQ(j.at("episodes").size(), 3U);
  EXPECT_TRUE(j.at("episodes")[0].contains("exposure_curve"));
  EXPECT_TRUE(std::filesystem::exists(dir.file("paths/0000_frontier.png")));
  const auto cmp = run_surveyor(
      dir, "eval --compare " + dir.file("frontier.json").string() + " " + dir.file("nearest.json").string());
  ASSERT_EQ(cmp.exit_code, 0) << cmp.output;
  EXPECT_NE(cmp.output.find("baseline"), std::string::npos) << cmp.output;
  // The planner at another lambda is its own row, measured against the default.
  const std::string other = dir.file("frontier_l01.json").string();
  ASSERT_EQ(run_surveyor(dir, "eval --maps " + set + " --planner frontier --lambda 0.1 --target 0.85 --json " + other)
                .exit_code,
            0);
  EXPECT_EQ(nlohmann::json::parse(read_file(other)).at("planner").get<std::string>(), "frontier-lambda0.1");
  const auto both = run_surveyor(dir, "eval --compare " + dir.file("frontier.json").string() + " " + other);
  ASSERT_EQ(both.exit_code, 0) << both.output;
  EXPECT_NE(both.output.find("frontier-lambda0.1"), std::string::npos) << both.output;
}

TEST(EvalCli, BadInputsExitOneNamingTheProblem) {
  TempDir dir;
  const std::string set = make_set(dir, 1);
  expect_cli_failure(dir, "eval --maps " + dir.file("missing.maps").string() + " --planner frontier", "missing.maps");
  expect_cli_failure(dir, "eval --maps " + set + " --target 1.5", "--target 1.5");
  expect_cli_failure(dir, "eval --maps " + set + " --target 0", "outside (0, 1]");
  expect_cli_failure(dir, "eval --maps " + set + " --planner teleport", "teleport");
  expect_cli_failure(dir, "eval --maps " + set + " --form cubic", "cubic");
  const auto truncated = dir.write("trunc.maps", read_file(set).substr(0, 20));
  expect_cli_failure(dir, "eval --maps " + truncated.string(), "trunc.maps");
  const auto bad_json = dir.write("bad.json", "{\"planner\": \"frontier\"}");
  expect_cli_failure(dir, "eval --compare " + bad_json.string(), "bad.json");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --target -1", "--target -1");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --switch-margins 0.1 -0.5", "--switch-margins -0.5");
  expect_cli_failure(dir, "eval --maps " + set + " --switch-margin -0.5", "switch_margin -0.5");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --return-weights 1 -2", "--return-weights -2");
  expect_cli_failure(dir, "eval --maps " + set + " --return-weight -2", "return_weight -2");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --finish-targets 0 1.2", "--finish-targets 1.2");
  expect_cli_failure(dir, "eval --maps " + set + " --finish-target 1.2", "finish_target 1.2");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --tour-weights 0.03 -1", "--tour-weights -1 is < 0");
  expect_cli_failure(dir, "eval --maps " + set + " --tour-weight -1", "tour_weight -1 must be >= 0");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --tour-weight-cluster-sizes 16 0",
                     "--tour-weight-cluster-sizes 0 is < 1");
  expect_cli_failure(dir, "eval --maps " + set + " --tour-weight-cluster-size 0",
                     "tour_weight_cluster_size 0 must be >= 1");
  expect_cli_failure(dir, "eval --maps " + set + " --tour-weight-min-cells 0", "tour_weight_min_cells 0 must be >= 1");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --room-factors 0.5 -1", "--room-factors -1");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --room-max-doors 0", "--room-max-doors 0 is < 1");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --end-exposures 0.9 1.5",
                     "--end-exposures 1.5 is outside [0, 1]");
  expect_cli_failure(dir, "tune-frontier --maps " + set + " --tour-cluster-sizes 0 2.5",
                     "--tour-cluster-sizes 2.5 is not a whole number");
  expect_cli_failure(dir, "eval --maps " + set + " --room-factor -1", "room_factor -1");
  expect_cli_failure(dir, "eval --maps " + set + " --room-factor 0.5 --room-radius -3", "room_radius -3");
}

std::string shipped_predictor() {
  return std::string(SURVEYOR_TEST_SOURCE_DIR) + "/deploy/models/predictor_d1.safetensors";
}

TEST(EvalCli, FrontierPlusPredRunsWithThePredictorAndReportsTheMapAccuracy) {
  TempDir dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 2 --seed 1000 --out " + set).exit_code, 0);
  const std::string pred = dir.file("pred.json").string();
  const std::string base = dir.file("base.json").string();
  auto r = run_surveyor(dir, "eval --maps " + set + " --planner frontier+pred --predictor " + shipped_predictor() +
                                 " --target 0.85 --threads 1 --json " + pred);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("final map accuracy"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("predictor_d1.safetensors"), std::string::npos) << r.output;
  r = run_surveyor(dir, "eval --maps " + set + " --planner frontier --target 0.85 --json " + base);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(read_file(pred));
  EXPECT_EQ(j.at("planner").get<std::string>(), "frontier+pred");
  EXPECT_TRUE(j.at("summary").at("prediction").get<bool>());
  for (const auto& e : j.at("episodes")) {
    EXPECT_EQ(e.at("collisions").get<int>(), 0);
    EXPECT_TRUE(e.at("prediction").get<bool>());
    EXPECT_GE(e.at("final_exposure").get<double>(), e.at("final_observed_exposure").get<double>());
    EXPECT_GT(e.at("predictions").get<int>(), 0);
    const auto& m = e.at("map");
    EXPECT_GT(m.at("decided").get<int>(), 0);
    EXPECT_LE(m.at("correct").get<int>(), m.at("decided").get<int>());
  }
  const double accuracy = j.at("summary").at("mean_map_accuracy").get<double>();
  EXPECT_GT(accuracy, 0.5);
  EXPECT_LE(accuracy, 1.0);
  const auto cmp = run_surveyor(dir, "eval --compare " + base + " " + pred);
  ASSERT_EQ(cmp.exit_code, 0) << cmp.output;
  EXPECT_NE(cmp.output.find("map acc"), std::string::npos) << cmp.output;
  EXPECT_NE(cmp.output.find("frontier+pred"), std::string::npos) << cmp.output;
}

TEST(EvalCli, FrontierPlusPredWithoutAUsablePredictorExitsOneNamingIt) {
  TempDir dir;
  const std::string set = make_set(dir, 1);
  expect_cli_failure(dir, "eval --maps " + set + " --planner frontier+pred", "--predictor");
  expect_cli_failure(
      dir, "eval --maps " + set + " --planner frontier+pred --predictor " + dir.file("missing.safetensors").string(),
      "missing.safetensors");
  const auto junk = dir.write("junk.safetensors", "not a safetensors file");
  expect_cli_failure(dir, "eval --maps " + set + " --planner frontier+pred --predictor " + junk.string(),
                     "junk.safetensors");
  // A PPO policy checkpoint is not a map predictor.
  const std::string policy = std::string(SURVEYOR_TEST_SOURCE_DIR) + "/deploy/models/wip/ppo_d1_98_global.safetensors";
  expect_cli_failure(dir, "eval --maps " + set + " --planner frontier+pred --predictor " + policy,
                     "ppo_d1_98_global.safetensors");
  expect_cli_failure(dir, "eval --maps " + set + " --planner frontier --predictor " + shipped_predictor(),
                     "--predictor");
  expect_cli_failure(
      dir,
      "eval --maps " + set + " --planner frontier+pred --predictor " + shipped_predictor() + " --predict-every-cells 0",
      "--predict-every-cells 0");
  expect_cli_failure(
      dir,
      "eval --maps " + set + " --planner frontier+pred --predictor " + shipped_predictor() + " --delta-obstacle 1.5",
      "--delta-obstacle 1.5");
}

// frontier+prior: the predictor shapes the gain estimates only, so the episodes are judged on the observed map
// as the frontier planner's are (no exposure with prediction, the final map is the observation).
TEST(EvalCli, FrontierPlusPriorIsJudgedOnTheObservedMap) {
  TempDir dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 2 --seed 1000 --out " + set).exit_code, 0);
  const std::string out = dir.file("prior.json").string();
  const auto r =
      run_surveyor(dir, "eval --maps " + set + " --planner frontier+prior --predictor " + shipped_predictor() +
                            " --delta-obstacle 0.5 --target 0.85 --threads 1 --json " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rays stopped by the predicted obstacles of predictor_d1.safetensors"), std::string::npos)
      << r.output;
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(j.at("planner").get<std::string>(), "frontier+prior-delta");
  EXPECT_FALSE(j.at("summary").at("prediction").get<bool>());
  // The predictor's runs and their cost are reported as for the +pred planners.
  EXPECT_NE(r.output.find(" runs/episode, "), std::string::npos) << r.output;
  EXPECT_GT(j.at("summary").at("predictions_per_episode").get<double>(), 1.0);
  EXPECT_GT(j.at("summary").at("mean_prediction_ms").get<double>(), 0.0);
  for (const auto& e : j.at("episodes")) {
    EXPECT_EQ(e.at("collisions").get<int>(), 0);
    EXPECT_TRUE(e.at("success").get<bool>());
    EXPECT_GT(e.at("predictions").get<int>(), 0);
    EXPECT_GE(e.at("final_exposure").get<double>(), 0.85);
    EXPECT_DOUBLE_EQ(e.at("map").at("correct").get<double>(), e.at("map").at("decided").get<double>());
  }
  expect_cli_failure(dir, "eval --maps " + set + " --planner frontier+prior",
                     "--planner frontier+prior needs --predictor");
  expect_cli_failure(
      dir, "eval --maps " + set + " --planner frontier+prior --predictor " + dir.file("gone.safetensors").string(),
      "gone.safetensors");
  expect_cli_failure(dir, "eval --maps " + set + " --planner frontier+prior --predictor-service",
                     "--predictor-service needs --delta-free and --delta-obstacle");
  expect_cli_failure(
      dir,
      "eval --maps " + set + " --planner frontier+prior --predictor " + shipped_predictor() + " --delta-obstacle -0.5",
      "--delta-obstacle -0.5 is outside [0, 1]");
}

// ppo+pred: a policy trained with the predictor in the loop carries the predictor and its δs, so
// `eval --planner ppo+pred --checkpoint` needs no other flag.
// A 32-decision goal policy trained with the shipped predictor in the loop on `set` at 85% (`extra`: more
// flags); returns the train command's result and the checkpoint's path.
std::pair<testing::CliResult, std::string> train_with_predictor(const TempDir& dir, const std::string& set,
                                                                const std::string& extra = "") {
  const std::string run = dir.file("run").string();
  const testing::CliResult r = run_surveyor(
      dir, "train --local --maps " + set + " --target 0.85 --run-dir " + run +
               " --num_envs=2 --num_steps=8 --num_minibatches=2 --update_epochs=1 --obs_window=64"
               " --obs_output=64 --total_env_steps=32 --threads=1 --goal_max_moves=8"
               " --frontier_prior=5 --predictor=" +
               shipped_predictor() + " --predictor_delta_free=0.9 --predictor_delta_obstacle=0.85" + extra);
  return {r, run + "/checkpoints/latest.safetensors"};
}

TEST(TrainCli, APolicyTrainedWithPredictionEvaluatesAsPpoPredFromItsCheckpointAlone) {
  TempDir dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 2 --seed 1000 --out " + set).exit_code, 0);
  auto [r, ckpt] = train_with_predictor(dir, set);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string out = dir.file("ppo_pred.json").string();
  r = run_surveyor(dir, "eval --maps " + set + " --planner ppo+pred --checkpoint " + ckpt +
                            " --target 0.85 --threads 1 --json " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ppo+pred(ppo (greedy)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("delta_free=0.9, delta_obstacle=0.85"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(j.at("planner").get<std::string>(), "ppo+pred-greedy");
  EXPECT_TRUE(j.at("summary").at("prediction").get<bool>());
  for (const auto& e : j.at("episodes")) {
    EXPECT_EQ(e.at("collisions").get<int>(), 0);
    EXPECT_GE(e.at("final_exposure").get<double>(), e.at("final_observed_exposure").get<double>());
  }
  // The flags override what the checkpoint says.
  r = run_surveyor(dir, "eval --maps " + set + " --planner ppo+pred --checkpoint " + ckpt +
                            " --target 0.85 --threads 1 --delta-free 0.93 --delta-obstacle 0.95 --limit 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("delta_free=0.93, delta_obstacle=0.95"), std::string::npos) << r.output;

  expect_cli_failure(dir, "eval --maps " + set + " --planner ppo+pred", "--planner ppo+pred needs --checkpoint");
  const std::string plain = std::string(SURVEYOR_TEST_SOURCE_DIR) + "/deploy/models/wip/ppo_d1_98_global.safetensors";
  expect_cli_failure(dir, "eval --maps " + set + " --planner ppo+pred --checkpoint " + plain,
                     "the policy checkpoint names no predictor");
  expect_cli_failure(dir, "eval --maps " + set + " --planner frontier+pred --checkpoint " + ckpt,
                     "apply to --planner ppo and ppo+pred");
  expect_cli_failure(dir, "eval --maps " + set + " --planner ppo --checkpoint " + ckpt,
                     "was trained with the map predictor " + shipped_predictor() +
                         " (predictor_use: map): evaluate it with --planner ppo+pred");
  expect_cli_failure(dir, "train --local --maps " + set + " --predictor=" + shipped_predictor(),
                     "'predictor' = " + shipped_predictor() + " needs goal actions");
}

// predictor_use prior: the policy was trained on the observed map with the predictor stopping its goal
// ranking's rays (frontier+prior's use), so eval judges it on the observed map, as ppo+prior.
TEST(TrainCli, APolicyTrainedWithThePredictorAsAPriorIsJudgedOnTheObservedMap) {
  TempDir dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 2 --seed 1000 --out " + set).exit_code, 0);
  auto [r, ckpt] = train_with_predictor(dir, set, " --predictor_use=prior");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string out = dir.file("ppo_prior.json").string();
  r = run_surveyor(dir, "eval --maps " + set + " --planner ppo+pred --checkpoint " + ckpt +
                            " --target 0.85 --threads 1 --json " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ppo+prior(ppo (greedy)"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(j.at("planner").get<std::string>(), "ppo+prior-greedy");
  EXPECT_FALSE(j.at("summary").at("prediction").get<bool>());
  for (const auto& e : j.at("episodes")) {
    EXPECT_EQ(e.at("collisions").get<int>(), 0);
    EXPECT_DOUBLE_EQ(e.at("final_exposure").get<double>(), e.at("final_observed_exposure").get<double>());
    EXPECT_GT(e.at("predictions").get<int>(), 0);
  }
  expect_cli_failure(
      dir,
      "train --local --maps " + set + " --goal_max_moves=8 --predictor_use=blockers --predictor=" + shipped_predictor(),
      "'predictor_use' = blockers must be map or prior");
  expect_cli_failure(dir, "train --local --maps " + set + " --predictor_use=prior",
                     "'predictor_use' = prior needs a predictor");
}

// Runs in the repository root while it lives, and goes back to the test's directory however the test ends.
struct InSourceDir {
  std::filesystem::path before = std::filesystem::current_path();
  InSourceDir() { std::filesystem::current_path(SURVEYOR_TEST_SOURCE_DIR); }
  ~InSourceDir() { std::filesystem::current_path(before); }
  InSourceDir(const InSourceDir&) = delete;
  InSourceDir& operator=(const InSourceDir&) = delete;
};

// The shipped ppo+pred policies load and plan from the repository root with no flag but the checkpoint (they
// name their predictor relative to it), on a map of their kind at their target.
TEST(ShippedModels, EveryPpoPredPolicyEvaluatesFromItsCheckpointAlone) {
  TempDir dir;
  const InSourceDir in_source_dir;
  for (const char* kind : {"d1", "d2"}) {
    const std::string set = dir.file(std::string(kind) + ".maps").string();
    ASSERT_EQ(
        run_surveyor(dir, fmt::format("maps generate --kind {} --count 1 --seed 1000 --out {}", kind, set)).exit_code,
        0);
    for (const char* target : {"98", "85"}) {
      const std::string ckpt = fmt::format("deploy/models/ppo_pred_{}_{}.safetensors", kind, target);
      const auto r =
          run_surveyor(dir, fmt::format("eval --maps {} --planner ppo+pred --checkpoint {} --target 0.{} --threads 1",
                                        set, ckpt, target));
      EXPECT_EQ(r.exit_code, 0) << ckpt << "\n" << r.output;
      EXPECT_NE(r.output.find(fmt::format("predictor predictor_{}.safetensors", kind)), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("success 100.00%"), std::string::npos) << ckpt << "\n" << r.output;
      // Trained before the planner's tour weight existed, they rank goals without it, as they were trained.
      EXPECT_NE(r.output.find("ranked with tour weight 0)"), std::string::npos) << r.output;
    }
  }
}

// The shipped PPO planner-action policies (issue 4) likewise: judged on the observed map as ppo+prior, choosing
// among the eight planners their checkpoints name.
TEST(ShippedModels, ThePpoPlannerPoliciesEvaluateFromTheirCheckpointsAlone) {
  TempDir dir;
  const InSourceDir in_source_dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 1 --seed 1000 --out " + set).exit_code, 0);
  for (const char* target : {"98", "85"}) {
    const std::string ckpt = fmt::format("deploy/models/ppo_d1_{}.safetensors", target);
    const auto r = run_surveyor(
        dir,
        fmt::format("eval --maps {} --planner ppo+pred --checkpoint {} --target 0.{} --threads 1", set, ckpt, target));
    EXPECT_EQ(r.exit_code, 0) << ckpt << "\n" << r.output;
    EXPECT_NE(r.output.find("ppo+prior(ppo (greedy)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("planner actions (lambda 0.3, then 0.05, 0.1, 0.15, 0.2, 0.45, 0.7, 1)"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("success 100.00%"), std::string::npos) << ckpt << "\n" << r.output;
  }
}

TEST(TrainCli, ShortLocalRunWritesMetricsAndACheckpointThatResumes) {
  TempDir dir;
  const std::string set = make_set(dir, 4);
  const std::string run = dir.file("run").string();
  const std::string small =
      " --num_envs=2 --num_steps=16 --num_minibatches=2 --update_epochs=1 --obs_window=64 --obs_output=64"
      " --total_env_steps=320 --threads=1 --checkpoint_every=2";
  auto r = run_surveyor(
      dir, "train --local --maps " + set + " --target 0.85 --run-dir " + run + " --stop-after-updates 3" + small);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("run/checkpoints/latest.safetensors")));
  r = run_surveyor(dir, "train --local --maps " + set + " --run-dir " + run + " --resume " + run +
                            "/checkpoints/latest.safetensors" + small);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resumed"), std::string::npos) << r.output;
  // 3 updates, then the remaining 7 of 320 / 32 = 10: one metrics record per update.
  const std::string metrics = read_file(dir.file("run/metrics.jsonl"));
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 10);
  // The resumed run kept the checkpoint's target (85%), not the default.
  EXPECT_NE(r.output.find("target_exposure=0.85"), std::string::npos) << r.output;

  // The trained policy evaluates with no flag but its checkpoint, and its curve plots.
  const std::string ckpt = run + "/checkpoints/latest.safetensors";
  r = run_surveyor(dir, "eval --maps " + set + " --planner ppo --checkpoint " + ckpt + " --target 0.85 --max-steps 50");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ppo (greedy)"), std::string::npos) << r.output;
  r = run_surveyor(dir, "eval --maps " + set + " --planner ppo --checkpoint " + ckpt +
                            " --sample --fallback-after 5 --max-steps 50");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("frontier fallback"), std::string::npos) << r.output;
  r = run_surveyor(dir, "plot-curve --metrics " + run +
                            "/metrics.jsonl --label run --offset 1000 --baseline-steps 100 --out " +
                            dir.file("c.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("c.png")));
  // An export drops the optimiser state (2/3 of the file) and evaluates move for move as the checkpoint.
  const std::string exported = dir.file("exported.safetensors").string();
  r = run_surveyor(dir, "export-policy --checkpoint " + ckpt + " --out " + exported);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(std::filesystem::file_size(exported), std::filesystem::file_size(ckpt) / 2);
  const std::string a = dir.file("a.json").string();
  const std::string b = dir.file("b.json").string();
  ASSERT_EQ(run_surveyor(dir, "eval --maps " + set + " --planner ppo --checkpoint " + ckpt +
                                  " --target 0.85 --max-steps 50 --json " + a)
                .exit_code,
            0);
  ASSERT_EQ(run_surveyor(dir, "eval --maps " + set + " --planner ppo --checkpoint " + exported +
                                  " --target 0.85 --max-steps 50 --json " + b)
                .exit_code,
            0);
  const auto ja = nlohmann::json::parse(read_file(a));
  const auto jb = nlohmann::json::parse(read_file(b));
  ASSERT_EQ(ja.at("episodes").size(), jb.at("episodes").size());
  for (std::size_t i = 0; i < ja.at("episodes").size(); ++i) {
    EXPECT_EQ(ja["episodes"][i].at("exposure_curve"), jb["episodes"][i].at("exposure_curve")) << i;
  }
  expect_cli_failure(dir, "train --local --maps " + set + " --run-dir " + run + " --resume " + exported,
                     "no optimiser state");
  expect_cli_failure(dir, "export-policy --checkpoint " + dir.file("nope.safetensors").string() + " --out x.st",
                     "nope.safetensors");
  expect_cli_failure(dir, "export-policy --checkpoint " + ckpt + " --out " + ckpt, "is the checkpoint itself");
  expect_cli_failure(dir, "export-policy --checkpoint " + ckpt, "--out FILE");
  expect_cli_failure(dir, "eval --maps " + set + " --planner ppo", "needs --checkpoint");
  expect_cli_failure(dir, "eval --maps " + set + " --planner ppo --checkpoint " + dir.write("junk.st", "junk").string(),
                     "junk.st");
  expect_cli_failure(dir, "eval --maps " + set + " --planner frontier --checkpoint " + ckpt, "apply to --planner ppo");
  expect_cli_failure(dir, "eval --maps " + set + " --planner ppo --checkpoint " + ckpt + " --fallback-after -2",
                     "--fallback-after -2");
  expect_cli_failure(dir,
                     "plot-curve --metrics " + dir.file("none.jsonl").string() + " --out " + dir.file("x.png").string(),
                     "none.jsonl");
  expect_cli_failure(
      dir, "plot-curve --metrics " + dir.write("bad.jsonl", "{\"global_step\": 1}\n").string() + " --out x.png",
      "bad.jsonl line 1");
  expect_cli_failure(dir, "plot-curve --metrics " + run + "/metrics.jsonl --label a --label b --out x.png",
                     "2 --label for 1");
  expect_cli_failure(dir, "plot-curve --metrics " + run + "/metrics.jsonl --offset 1 --offset 2 --out x.png",
                     "2 --offset for 1");
  expect_cli_failure(dir, "train --local --maps " + set + " --learning_rate=fast", "learning_rate");
  expect_cli_failure(dir, "train --local --maps " + set + " --no_such_field=1", "no_such_field");
  expect_cli_failure(dir, "train --local --maps " + set + " --target 2", "target_exposure");
  expect_cli_failure(dir, "train --local --maps " + set + " --resume " + dir.write("junk.safetensors", "junk").string(),
                     "junk.safetensors");
  expect_cli_failure(dir, "train --local --maps " + set + " --resume " + ckpt + " --init-from " + ckpt,
                     "exclude each other");
}

}  // namespace
}  // namespace surveyor
