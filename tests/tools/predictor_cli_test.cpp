// The real `surveyor train-predictor`, `eval-predictor` and `tune-predictor` end to end on tiny inputs
// (a 2 + 2-layer network, a few steps), resuming, and every bad input exiting 1 naming the file or field.
#include <algorithm>
#include <string>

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

const std::string kTiny =
    " --channels=4,8 --strides=2,2 --batch_size=2 --total_steps=4 --eval_every=2 --validation_samples=4"
    " --snapshots_per_episode=2 --validation_fraction=0.34 --tune_maps=2 --tune_levels=0.2,0.4 --threads=1";

TEST(PredictorCli, TrainsTunesEvaluatesAndResumes) {
  TempDir dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 5 --seed 1 --out " + set).exit_code, 0);
  const std::string run = dir.file("run").string();
  auto r = run_surveyor(dir, "train-predictor --maps " + set + " --out " + run + kTiny);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("delta_free"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("training observations from 3 maps"), std::string::npos) << r.output;  // 2 of 5 validate
  const std::string metrics = read_file(dir.file("run/metrics.jsonl"));
  EXPECT_EQ(std::count(metrics.begin(), metrics.end(), '\n'), 3);  // steps 2 and 4, then the tuning record
  const auto first = nlohmann::json::parse(metrics.substr(0, metrics.find('\n')));
  EXPECT_EQ(first.at("step"), 2);
  EXPECT_TRUE(first.contains("losses/val_bce_unobserved"));
  ASSERT_TRUE(std::filesystem::exists(dir.file("run/predictor.safetensors")));

  const std::string json = dir.file("eval.json").string();
  r = run_surveyor(dir, "eval-predictor --maps " + set + " --checkpoint " + run +
                            "/predictor.safetensors --levels 0.2,0.4 --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("synthesized"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("trained on this map set"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(j.at("levels").size(), 2U);
  const auto& level = j.at("levels")[1];
  EXPECT_EQ(level.at("level"), 0.4);
  EXPECT_EQ(level.at("maps"), 5);
  for (const char* cls : {"free", "obstacle"}) {
    const double f1 = level.at("synthesized").at(cls).at("f1").get<double>();
    EXPECT_GE(f1, 0.0);
    EXPECT_LE(f1, 1.0);
    // Over the decided cells an undecided cell is no miss, so the recall and F1 can only be higher.
    const auto& c = level.at("synthesized").at(cls);
    EXPECT_GE(c.at("recall_decided").get<double>(), c.at("recall").get<double>()) << c.dump();
    EXPECT_GE(c.at("f1_decided").get<double>(), f1) << c.dump();
    EXPECT_LE(c.at("f1_decided").get<double>(), 1.0);
  }
  EXPECT_TRUE(level.at("synthesized").contains("min_f1_decided")) << level.dump();
  EXPECT_NE(r.output.find("  decided "), std::string::npos) << r.output;
  // Observed cells are overlaid, so the synthesised map decides at least the observed share.
  EXPECT_GE(level.at("synthesized").at("decided").get<double>(), level.at("observed").get<double>() - 1e-12);

  r = run_surveyor(dir, "tune-predictor --maps " + set + " --checkpoint " + run +
                            "/predictor.safetensors --levels 0.3 --out " + dir.file("tuned.safetensors").string() +
                            " --target-precision 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_surveyor(dir, "eval-predictor --maps " + set + " --checkpoint " + dir.file("tuned.safetensors").string() +
                            " --levels 0.3 --delta-free 0 --delta-obstacle 0");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("delta_free 0 delta_obstacle 0"), std::string::npos) << r.output;

  r = run_surveyor(dir, "train-predictor --maps " + set + " --out " + run + " --resume " + run +
                            "/checkpoints/latest.safetensors --total_steps=6");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resumed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("trained 6 steps"), std::string::npos) << r.output;
}

// The losses of every metrics.jsonl record (the timings differ between runs).
std::string losses_of(const std::string& metrics) {
  std::string out;
  std::size_t at = 0;
  while (at < metrics.size()) {
    const std::size_t end = metrics.find('\n', at);
    const auto j = nlohmann::json::parse(metrics.substr(at, end - at));
    if (j.contains("losses/train"))
      out += j.at("losses/train").dump() + " " + j.at("losses/val").dump() + " " +
             j.at("losses/val_bce_unobserved").dump() + "\n";
    at = end + 1;
  }
  return out;
}

TEST(PredictorCli, ADatasetCacheIsWrittenOnceThenReadGivingTheSameTrainingAndAnotherSeedIsRefused) {
  TempDir dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 5 --seed 1 --out " + set).exit_code, 0);
  const std::string cache = " --dataset_cache=" + dir.file("cache").string();
  auto r = run_surveyor(dir, "train-predictor --maps " + set + " --out " + dir.file("a").string() + kTiny + cache);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dataset: wrote"), std::string::npos) << r.output;
  ASSERT_TRUE(std::filesystem::exists(dir.file("cache/train.samples")));
  ASSERT_TRUE(std::filesystem::exists(dir.file("cache/validation.samples")));
  r = run_surveyor(dir, "train-predictor --maps " + set + " --out " + dir.file("b").string() + kTiny + cache);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dataset: read"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("dataset: wrote"), std::string::npos) << r.output;
  const std::string a = losses_of(read_file(dir.file("a/metrics.jsonl")));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, losses_of(read_file(dir.file("b/metrics.jsonl"))));
  expect_cli_failure(dir,
                     "train-predictor --maps " + set + " --out " + dir.file("c").string() + kTiny + cache + " --seed=2",
                     "train.samples: made for another dataset");
}

TEST(PredictorCli, BadInputsExitOneNamingTheFileOrField) {
  TempDir dir;
  const std::string set = dir.file("d1.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 3 --seed 1 --out " + set).exit_code, 0);
  const std::string missing = dir.file("missing.safetensors").string();
  expect_cli_failure(dir, "eval-predictor --maps " + set + " --checkpoint " + missing, "missing.safetensors");
  const auto corrupt = dir.write("corrupt.safetensors", std::string("\x10\x00\x00\x00\x00\x00\x00\x00{\"a\":", 13));
  expect_cli_failure(dir, "eval-predictor --maps " + set + " --checkpoint " + corrupt.string(), "corrupt.safetensors");
  const auto truncated = dir.write("trunc.maps", read_file(set).substr(0, 40));
  expect_cli_failure(dir, "eval-predictor --maps " + truncated.string() + " --checkpoint " + missing, "trunc.maps");
  expect_cli_failure(dir, "train-predictor --maps " + truncated.string() + " --out " + dir.file("r").string() + kTiny,
                     "trunc.maps");
  expect_cli_failure(dir, "eval-predictor --maps " + set + " --checkpoint " + missing + " --delta-free 1.5",
                     "--delta-free 1.5");
  expect_cli_failure(dir, "eval-predictor --maps " + set + " --checkpoint " + missing + " --levels 0.5,x", "--levels");
  expect_cli_failure(dir, "train-predictor --maps " + set + " --out " + dir.file("r").string() + " --loss_cells=walls",
                     "loss_cells");
  expect_cli_failure(dir,
                     "train-predictor --maps " + set + " --out " + dir.file("r").string() + " --target_precision=0",
                     "target_precision");
  expect_cli_failure(dir, "train-predictor --maps " + set + " --out " + dir.file("r").string() + " --channels=4,x",
                     "channels");
  expect_cli_failure(dir, "train-predictor --maps " + set + " --out " + dir.file("r").string() + " --no_such_field=1",
                     "no_such_field");
  expect_cli_failure(dir, "train-predictor --maps " + set + " --out " + dir.file("r").string() + " --resume " + missing,
                     "missing.safetensors");
}

// d2: varied-size maps train through the size buckets, and the shipped d2 predictor loads with its δs and
// predicts d2 maps far better than the observation alone (free F1 ~0.66 at 50% for d1 with nothing predicted).
TEST(PredictorCli, TrainsOnVariedSizeD2MapsAndTheShippedD2PredictorScoresD2Maps) {
  TempDir dir;
  const std::string set = dir.file("d2.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d2 --count 5 --seed 100 --out " + set).exit_code, 0);
  auto r = run_surveyor(dir, "train-predictor --maps " + set + " --out " + dir.file("run").string() + kTiny);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("size buckets"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("inputs padded per batch"), std::string::npos) << r.output;

  const std::string json = dir.file("eval_d2.json").string();
  r = run_surveyor(dir, "eval-predictor --maps " + set + " --checkpoint " + std::string(SURVEYOR_TEST_SOURCE_DIR) +
                            "/deploy/models/predictor_d2.safetensors --levels 0.5 --threads 1 --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("delta_free 0 delta_obstacle 0.8"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read_file(json));
  const auto& level = j.at("levels").at(0);
  EXPECT_EQ(level.at("maps"), 5);
  EXPECT_GT(level.at("synthesized").at("free").at("f1").get<double>(), 0.95) << level.dump();
  EXPECT_GT(level.at("synthesized").at("obstacle").at("f1").get<double>(), 0.6) << level.dump();
  EXPECT_GT(level.at("synthesized").at("decided").get<double>(), 0.9) << level.dump();
}

std::string shipped_predictor() {
  return std::string(SURVEYOR_TEST_SOURCE_DIR) + "/deploy/models/predictor_d1.safetensors";
}

TEST(PredictorCli, TunesDeltasForPlanningByTheFewestStepsWithinTheAccuracyBound) {
  TempDir dir;
  const std::string set = dir.file("d1_tune.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d1 --count 2 --seed 100 --out " + set).exit_code, 0);
  const std::string json = dir.file("tune.json").string();
  const std::string tune = "tune-predictor --planning --maps " + set + " --checkpoint " + shipped_predictor() +
                           " --delta-obstacle-grid 0.95 --threads 1";
  const std::string base = tune + " --target 0.85 --delta-free-grid 0.5,0.96";
  for (const double bound : {0.9, 1.0}) {
    const auto r = run_surveyor(dir, fmt::format("{} --min-map-accuracy {} --json {}", base, bound, json));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("chosen: "), std::string::npos) << r.output;
    const auto j = nlohmann::json::parse(read_file(json));
    ASSERT_EQ(j.at("table").size(), 2U);
    // Each row's verdict follows from its numbers, and the choice is the fewest steps among the rows that pass.
    const nlohmann::json* best = nullptr;
    for (const auto& row : j.at("table")) {
      const bool ok = row.at("success_rate").get<double>() >= 1.0 && row.at("mean_map_accuracy").get<double>() >= bound;
      EXPECT_EQ(row.at("meets_bound").get<bool>(), ok) << row.dump();
      if (ok && (best == nullptr || row.at("mean_steps").get<double>() < best->at("mean_steps").get<double>()))
        best = &row;
    }
    EXPECT_EQ(j.at("met").get<bool>(), best != nullptr) << j.dump();
    if (best != nullptr) {
      EXPECT_EQ(j.at("delta_free"), best->at("delta_free"));
      EXPECT_EQ(j.at("delta_obstacle"), best->at("delta_obstacle"));
    } else {
      EXPECT_NE(r.output.find("chosen: none"), std::string::npos) << r.output;
    }
  }

  expect_cli_failure(dir, tune + " --delta-free-grid 0.5,1.5", "--delta-free-grid: 1.5");
  expect_cli_failure(dir, base + " --min-map-accuracy 2", "--min-map-accuracy 2");
  expect_cli_failure(dir, base + " --out " + dir.file("x.safetensors").string(), "drop --out");
  expect_cli_failure(dir, tune + " --target 0", "--target 0");
}

}  // namespace
}  // namespace surveyor
