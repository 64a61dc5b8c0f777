#pragma once
// Helpers for DDS tests: a private run (partition) per test, so parallel ctest processes never cross, and
// waiting for samples with a deadline instead of sleeping.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include "common/dds/reader.hpp"

namespace surveyor::dds::testing {

// "<Suite>.<Test>-<pid>" with characters outside [A-Za-z0-9_.-] replaced by '_'.
inline std::string private_run_name(const std::string& suffix = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name =
      std::string(info->test_suite_name()) + "." + info->name() + "-" + std::to_string(::getpid()) + suffix;
  for (char& c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' || c == '-';
    if (!ok) c = '_';
  }
  return name;
}

// Takes until `count` messages arrived or `timeout` passed; returns what arrived.
template <class Binding>
std::vector<typename Binding::Message> take_at_least(Reader<Binding>& reader, std::size_t count,
                                                     std::chrono::milliseconds timeout) {
  std::vector<typename Binding::Message> got;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (got.size() < count) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds::zero() || !reader.wait_for_data(left)) break;
    for (auto& m : reader.take_all()) got.push_back(std::move(m));
  }
  return got;
}

inline constexpr std::chrono::seconds kWait{5};  // generous: only a failing test waits this long

}  // namespace surveyor::dds::testing
