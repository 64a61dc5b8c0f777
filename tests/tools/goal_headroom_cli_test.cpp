// `surveyor goal-headroom` end to end on a tiny d2 set, and its bad inputs.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/util/atomic_file.hpp"
#include "tests/support/cli.hpp"

namespace surveyor {
namespace {

using testing::expect_cli_failure;
using testing::run_surveyor;
using testing::TempDir;

TEST(GoalHeadroomCli, ReportsEachMapsBestDeviationAndASummary) {
  TempDir dir;
  const std::string set = dir.file("d2.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d2 --count 2 --seed 1000 --out " + set).exit_code, 0);
  const std::string json = dir.file("headroom.json").string();
  const auto r = run_surveyor(dir, "goal-headroom --maps " + set + " --target 0.85 --stride 25 --json " + json);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("best deviation"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read_file(json));
  ASSERT_EQ(j.at("records").size(), 2U);
  for (const auto& rec : j.at("records")) {
    EXPECT_GT(rec.at("deviations").get<int>(), 0);
    EXPECT_LE(rec.at("better_deviations").get<int>(), rec.at("deviations").get<int>());
    // The best is never worse than the planner: a success with at most its steps (or the planner's own).
    if (rec.at("planner_success").get<bool>()) {
      EXPECT_TRUE(rec.at("best_success").get<bool>());
      EXPECT_LE(rec.at("best_steps").get<int>(), rec.at("planner_steps").get<int>());
    }
    if (rec.at("best_move").get<int>() < 0) {
      EXPECT_EQ(rec.at("best_steps"), rec.at("planner_steps"));
    }
  }
  EXPECT_EQ(j.at("summary").at("maps").get<int>(), 2);
}

TEST(GoalHeadroomCli, BadInputsExitOneNamingTheProblem) {
  TempDir dir;
  const std::string set = dir.file("d2.maps").string();
  ASSERT_EQ(run_surveyor(dir, "maps generate --kind d2 --count 1 --seed 1000 --out " + set).exit_code, 0);
  expect_cli_failure(dir, "goal-headroom --maps " + dir.file("missing.maps").string(), "missing.maps");
  expect_cli_failure(dir, "goal-headroom --maps " + set + " --target 1.5", "--target 1.5");
  expect_cli_failure(dir, "goal-headroom --maps " + set + " --stride 0", "stride 0 must be >= 1");
  expect_cli_failure(dir, "goal-headroom --maps " + set + " --goal-max-moves 0", "max_moves 0 must be >= 1");
  expect_cli_failure(dir, "goal-headroom --maps " + set + " --threads 0", "--threads 0");
  expect_cli_failure(dir, "goal-headroom --maps " + set + " --limit -2", "--limit -2");
}

}  // namespace
}  // namespace surveyor
