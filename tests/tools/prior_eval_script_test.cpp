// tools/experiments/prior_eval.sh (the frontier+prior tables of docs/RESULTS.md): the arguments it refuses
// before it writes or runs anything.
#include <string>

#include <gtest/gtest.h>

#include "tests/support/cli.hpp"

namespace surveyor {
namespace {

using testing::expect_refusal;
using testing::run_command;
using testing::TempDir;

void expect_script_failure(const TempDir& dir, const std::string& args, const std::string& needle) {
  expect_refusal(
      run_command(dir, "bash '" + std::string(SURVEYOR_TEST_SOURCE_DIR) + "/tools/experiments/prior_eval.sh' " + args),
      args, needle);
}

TEST(PriorEvalScript, RefusesAnUnknownModeOrKindNamingIt) {
  TempDir dir;
  expect_script_failure(dir, "", "usage: prior_eval.sh tune|heldout [KINDS] (got mode '')");
  expect_script_failure(dir, "evaluate", "(got mode 'evaluate')");
  expect_script_failure(dir, "tune 'd1 d3'", "unknown kind 'd3' (d1 or d2)");
  expect_script_failure(dir, "heldout D1", "unknown kind 'D1' (d1 or d2)");
}

}  // namespace
}  // namespace surveyor
