#pragma once
// Shared by the fuzz targets (fuzz/*_fuzz.cpp). A target feeds bytes to one parser of outside input and
// checks the parser's contract:
//  - bad input throws std::runtime_error whose message names the source (anything else escaping, or a
//    crash, hang or sanitizer report, is a finding);
//  - good input gives a value that passes the invariants its consumers rely on.
// A broken contract calls fuzz_fail, which aborts so libFuzzer (and the replay tests) record the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <span>
#include <string>
#include <string_view>

#include <spdlog/spdlog.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace surveyor::fuzz {

// The parsers log what they infer (an importer's default start, ...): millions of lines at fuzzing speed.
inline const bool kLoggingOff = [] {
  spdlog::set_level(spdlog::level::off);
  return true;
}();

// With SURVEYOR_FUZZ_VERBOSE set, targets say what happened to each input (for triage and for checking
// that the seeds are accepted); otherwise silent, since libFuzzer runs millions of inputs.
inline void note(std::string_view what) {
  static const bool verbose = std::getenv("SURVEYOR_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "  %.*s\n", static_cast<int>(what.size()), what.data());
}

[[noreturn]] inline void fuzz_fail(std::string_view what) {
  std::fprintf(stderr, "fuzz contract broken: %.*s\n", static_cast<int>(what.size()), what.data());
  std::abort();
}

// Every error must say which file or sample it is about.
inline void expect_names_source(const std::exception& e, std::string_view source) {
  note(std::string("rejected: ") + e.what());
  if (std::string_view(e.what()).find(source) == std::string_view::npos) {
    fuzz_fail(std::string("error does not name '") + std::string(source) + "': " + e.what());
  }
}

inline std::string_view as_text(std::span<const std::uint8_t> bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

}  // namespace surveyor::fuzz
