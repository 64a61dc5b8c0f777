#pragma once
// A private scratch directory per test, removed afterwards (tests of file readers and writers).
#include <filesystem>
#include <random>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "common/util/atomic_file.hpp"

namespace surveyor::testing {

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string tag = info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "maps";
    path_ = std::filesystem::temp_directory_path() / ("surveyor-" + tag + "-" + std::to_string(std::random_device{}()));
    std::filesystem::create_directories(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);  // best effort; never throw from a destructor
  }

  [[nodiscard]] std::filesystem::path file(std::string_view name) const { return path_ / name; }
  // Writes `contents` to `name` inside the directory and returns its path.
  std::filesystem::path write(std::string_view name, std::string_view contents) const {
    write_file_atomically(file(name), contents);
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

}  // namespace surveyor::testing
