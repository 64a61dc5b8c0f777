// The real `surveyor bench nn` end to end: one timed step per row on a small actor-critic input, every row
// of issue 3 at both thread counts as one JSON record per line, the table without --json, and every bad
// option exits 1 naming it.
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli.hpp"

namespace surveyor {
namespace {

using testing::expect_cli_failure;
using testing::run_surveyor;
using testing::TempDir;

TEST(BenchCli, NnJsonPrintsOneRecordPerRowWithTheIssueFields) {
  TempDir dir;
  const auto r = run_surveyor(dir, "bench nn --json --iterations 1 --threads 1,2 --side 36");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::set<std::tuple<std::string, std::string, int, int>> rows;
  std::istringstream lines(r.output);
  std::string line;
  while (std::getline(lines, line)) {
    SCOPED_TRACE(line);
    const auto j = nlohmann::json::parse(line);  // every line is one record, nothing else on stdout
    const auto net = j.at("net").get<std::string>();
    const auto op = j.at("op").get<std::string>();
    rows.emplace(net, op, j.at("batch").get<int>(), j.at("threads").get<int>());
    // The actor-critic sees the 36 x 36 observation; the map predictor the map padded to its stride of 32,
    // one-hot in 3 channels.
    EXPECT_EQ(j.at("input").get<std::string>(), net == "actor_critic" ? "36x36x1" : "64x64x3");
    EXPECT_EQ(j.at("steps").get<int>(), 1);
    for (const char* key : {"samples_per_s", "gflops", "samples_per_cpu_s", "cpu_util", "seconds"}) {
      const double v = j.at(key).get<double>();
      EXPECT_TRUE(std::isfinite(v) && v > 0.0) << key << " = " << v;
    }
    // samples/s is batch over the timed step's wall time.
    EXPECT_NEAR(j.at("samples_per_s").get<double>() * j.at("seconds").get<double>(), j.at("batch").get<double>(),
                1e-6 * j.at("batch").get<double>());
  }
  std::set<std::tuple<std::string, std::string, int, int>> expected;
  for (const int threads : {1, 2}) {
    expected.emplace("actor_critic", "forward", 1, threads);
    expected.emplace("actor_critic", "forward", 64, threads);
    expected.emplace("actor_critic", "train_step", 256, threads);
    expected.emplace("map_predictor", "forward", 1, threads);
    expected.emplace("map_predictor", "train_step", 32, threads);
  }
  EXPECT_EQ(rows, expected);
}

TEST(BenchCli, NnTableWithoutJsonAndNetFilter) {
  TempDir dir;
  const auto r = run_surveyor(dir, "bench nn --net actor_critic --iterations 1 --threads 1 --side 40");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("samples/s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("40x40x1"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("map_predictor"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('{'), std::string::npos) << r.output;
}

TEST(BenchCli, NnBadOptionsExitOneNamingTheOption) {
  TempDir dir;
  expect_cli_failure(dir, "bench nn --threads 0", "--threads 0");
  expect_cli_failure(dir, "bench nn --threads 1,300", "--threads 300");
  expect_cli_failure(dir, "bench nn --side 20", "--side 20");
  expect_cli_failure(dir, "bench nn --net resnet", "--net resnet");
  expect_cli_failure(dir, "bench nn --min-time 0", "--min-time 0");
  expect_cli_failure(dir, "bench nn --iterations -1", "--iterations -1");
}

}  // namespace
}  // namespace surveyor
