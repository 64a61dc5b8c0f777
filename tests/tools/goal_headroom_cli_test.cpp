// `surveyor goal-headroom` end to end on a tiny d2 set, and its bad inputs.
#include <algorithm>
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

namespace surveyor {
namespace {

// An L-shaped HouseExpo floor (8 x 6 m at 0.25 m: a few hundred cells), imported as a one-map set.
std::string small_map_set(const testing::TempDir& dir) {
  const auto json = dir.write("l.json", R"({"id": "l-floor", "verts": [[0,0],[8,0],[8,3],[4,3],[4,6],[0,6]]})");
  std::string set = dir.file("l.maps").string();
  const auto r = testing::run_surveyor(dir, "maps import --format houseexpo " + json.string() + " --out " + set);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return set;
}

std::size_t line_count(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(GoalLabelsCli, WritesLabelsAndResumesWithoutRedoingOrLosingAnEpisode) {
  testing::TempDir dir;
  const std::string set = small_map_set(dir);
  const std::string out = dir.file("labels.jsonl").string();
  const std::string args =
      "goal-labels --maps " + set + " --out " + out + " --target 0.9 --decision-stride 3 --random-starts 1";
  const auto first = testing::run_surveyor(dir, args);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string written = read_file(out);
  ASSERT_GT(line_count(written), 0U);
  for (std::size_t begin = 0; begin < written.size();) {
    const std::size_t end = written.find('\n', begin);
    const auto j = nlohmann::json::parse(written.substr(begin, end - begin));
    EXPECT_EQ(j.at("map_id"), "l-floor");
    EXPECT_EQ(j.at("steps").size(), 8U);
    begin = end + 1;
  }
  // Again: both episodes are in the file, nothing is redone.
  const auto again = testing::run_surveyor(dir, args);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("0 episodes to do"), std::string::npos) << again.output;
  EXPECT_EQ(read_file(out), written);
  // A run stopped mid-line: the torn line is cut off, the complete ones are kept and nothing is redone.
  write_file_atomically(out, written + written.substr(0, 30));
  const auto torn = testing::run_surveyor(dir, args);
  ASSERT_EQ(torn.exit_code, 0) << torn.output;
  EXPECT_NE(torn.output.find("the last line was torn"), std::string::npos) << torn.output;
  EXPECT_EQ(read_file(out), written);
  // Resuming with another task would mix labels of two tasks in one file: refused, the file untouched.
  testing::expect_cli_failure(dir, args + " --goal-max-moves 8",
                              "label 1 was measured with target 0.9, max_steps 400, goal_max_moves 16, not target 0.9, "
                              "max_steps 400, goal_max_moves 8");
  EXPECT_EQ(read_file(out), written);
}

TEST(GoalLabelsCli, BadInputsExitOneNamingTheProblem) {
  testing::TempDir dir;
  const std::string set = small_map_set(dir);
  const std::string out = " --out " + dir.file("labels.jsonl").string();
  testing::expect_cli_failure(dir, "goal-labels --maps " + dir.file("missing.maps").string() + out, "missing.maps");
  testing::expect_cli_failure(dir, "goal-labels --maps " + set + out + " --target 0", "--target 0");
  testing::expect_cli_failure(dir, "goal-labels --maps " + set + out + " --decision-stride 0",
                              "decision_stride 0 must be >= 1");
  testing::expect_cli_failure(dir, "goal-labels --maps " + set + out + " --random-starts -1", "--random-starts -1");
  testing::expect_cli_failure(dir, "goal-labels --maps " + set + out + " --threads 99", "--threads 99");
  // An existing label file of another map set is not appended to.
  const std::string other =
      dir.write(
             "other.jsonl",
             std::string(
                 R"({"map_index":0,"map_id":"elsewhere","episode":0,"start":0,"moves":"","steps":[1,1,1,1,1,1,1,1],"success":[true,true,true,true,true,true,true,true],"exposure":[1,1,1,1,1,1,1,1],"target":0.98,"max_steps":400,"goal_max_moves":16})") +
                 "\n")
          .string();
  testing::expect_cli_failure(dir, "goal-labels --maps " + set + " --out " + other,
                              "label 1 is on map 'elsewhere', but map 0 of the map set is 'l-floor'");
  const std::string garbage = dir.write("garbage.jsonl", "[1, 2]\n").string();
  testing::expect_cli_failure(dir, "goal-labels --maps " + set + " --out " + garbage,
                              "garbage.jsonl:1: not a goal label");
}

}  // namespace
}  // namespace surveyor
