#pragma once
// Runs the real `surveyor` binary (or another command line) from tests: exit code and combined output, for
// end-to-end and bad-input tests of the CLI and the experiment scripts.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "common/util/atomic_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace surveyor::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs the shell command line `command` with output captured in a file inside `dir`.
inline CliResult run_command(const TempDir& dir, const std::string& command) {
  const auto log = dir.file("cli.log");
  const std::string cmd = command + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.output = std::filesystem::exists(log) ? read_file(log) : "";
  return r;
}

// Runs `surveyor <args>` with output captured in a file inside `dir`.
inline CliResult run_surveyor(const TempDir& dir, const std::string& args) {
  // Appended piece by piece: gcc 12 reports a false -Wrestrict for "literal" + std::string here.
  std::string command = "'";
  command += SURVEYOR_TEST_BIN_DIR;
  command += "/surveyor' ";
  command += args;
  return run_command(dir, command);
}

// Expects exit code 1 and the output to contain `needle` (usually the file or the option at fault); `what`
// (the command or its arguments) names the case in a failure message.
inline void expect_refusal(const CliResult& r, const std::string& what, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 1) << what << "\n" << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << what << "\n" << r.output;
}

// Runs `python3 tools/experiments/<script> <args>` from the source tree.
inline CliResult run_python_script(const TempDir& dir, const std::string& script, const std::string& args) {
  std::string command = "python3 '";
  command += SURVEYOR_TEST_SOURCE_DIR;
  command += "/tools/experiments/" + script + "' " + args;
  return run_command(dir, command);
}

// expect_refusal for a Python experiment script, which also must not die with a traceback.
inline void expect_script_refusal(const TempDir& dir, const std::string& script, const std::string& args,
                                  const std::string& needle) {
  const CliResult r = run_python_script(dir, script, args);
  expect_refusal(r, args, needle);
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << args << "\n" << r.output;
}

// expect_refusal for `surveyor <args>`.
inline void expect_cli_failure(const TempDir& dir, const std::string& args, const std::string& needle) {
  expect_refusal(run_surveyor(dir, args), args, needle);
}

}  // namespace surveyor::testing
