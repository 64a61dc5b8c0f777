// tools/experiments/episode_returns.py (docs/RESULTS.md "The reward PPO maximises"): the returns it computes
// from a hand-made eval run, against values worked out by hand, and every input it refuses.
#include <string>

#include <gtest/gtest.h>

#include "common/util/atomic_file.hpp"
#include "tests/support/cli.hpp"

namespace surveyor {
namespace {

using testing::CliResult;
using testing::expect_script_refusal;
using testing::run_python_script;
using testing::TempDir;

constexpr const char* kScript = "episode_returns.py";

// One episode on a 10-cell map, target 0.9: a move exposing 2 cells (E 0.6), a collision, a move exposing 4
// (E 1.0, past the target). The bad-input cases change the building cells or the path.
std::string run_json(const std::string& map_id, int building_cells = 10,
                     const std::string& path = "[[1, 1], [2, 1], [2, 1], [3, 1]]") {
  std::string json = R"({"target": 0.9, "episodes": [{"map_id": ")";
  json += map_id;
  json += R"(", "steps": 3, "success": true, "map": {"building_cells": )";
  json += std::to_string(building_cells);
  json += R"(}, "exposure_curve": [0.4, 0.6, 0.6, 1.0], "path": )";
  json += path;
  json += "}]}";
  return json;
}

TEST(EpisodeReturnsScript, ComputesBothRewardFormsAsWorkedOutByHand) {
  TempDir dir;
  write_file_atomically(dir.file("run.json"), run_json("m0"));
  const CliResult r =
      run_python_script(dir, kScript, "--d 10 --w 0.1 --collision 2 --gamma 0.5 " + dir.file("run.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Per cell: 3.592 (-1 + 10 * 2 * (0.6^4 + 0.1)), -3 (collision), 43 (-1 + 10 * 4 * (1 + 0.1)); gamma 0.5:
  // 3.592 - 1.5 + 10.75 = 12.842; gamma 1: 43.592. Integral (F(E) = E^5 / 5 + 0.1 E, E capped at 0.9):
  // -1 + 100 * (F(0.6) - F(0.4)) = 2.3504, -3, -1 + 100 * (F(0.9) - F(0.6)) = 12.2546; 11.6050. Past the
  // target: (1.0 - 0.9) * 10 = 1 cell.
  EXPECT_NE(r.output.find("100%     3.0                   12.8               43.6               11.6          1.0"),
            std::string::npos)
      << r.output;
}

TEST(EpisodeReturnsScript, RefusesBadInputNamingTheFile) {
  TempDir dir;
  write_file_atomically(dir.file("a.json"), run_json("m0"));
  write_file_atomically(dir.file("b.json"), run_json("m1"));
  write_file_atomically(dir.file("text.json"), "steps: 3");
  write_file_atomically(dir.file("other.json"), R"({"target": 0.9, "runs": []})");
  write_file_atomically(dir.file("empty.json"), R"({"target": 0.9, "episodes": []})");
  write_file_atomically(dir.file("short_path.json"), run_json("m0", 10, "[[1, 1], [2, 1], [2, 1]]"));
  write_file_atomically(dir.file("no_cells.json"), run_json("m0", 0));
  const std::string a = dir.file("a.json").string();
  expect_script_refusal(dir, kScript, a + " " + dir.file("b.json").string(), "b.json: its maps are not those of");
  expect_script_refusal(dir, kScript, dir.file("missing.json").string(), "missing.json: No such file or directory");
  expect_script_refusal(dir, kScript, dir.file("text.json").string(), "text.json: not JSON");
  expect_script_refusal(dir, kScript, dir.file("other.json").string(), "other.json: not an eval --json run (KeyError");
  expect_script_refusal(dir, kScript, dir.file("empty.json").string(), "empty.json: the run has no episodes");
  expect_script_refusal(dir, kScript, dir.file("short_path.json").string(),
                        "short_path.json: not an eval --json run (ValueError: map m0: exposure_curve (4) and path (3) "
                        "lengths disagree or are 0)");
  expect_script_refusal(dir, kScript, dir.file("no_cells.json").string(),
                        "no_cells.json: not an eval --json run (ValueError: map m0: building_cells 0 is below 1)");
  expect_script_refusal(dir, kScript, "--gamma 0 " + a, "--gamma 0.0 is outside (0, 1]");
  expect_script_refusal(dir, kScript, "--d -1 " + a, "--d, --w and --collision must be >= 0");
}

}  // namespace
}  // namespace surveyor
