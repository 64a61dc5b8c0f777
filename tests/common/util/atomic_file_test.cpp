#include "common/util/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace surveyor {
namespace {

TEST(AtomicFile, ReplacesContentAndLeavesNoTemporaryBehind) {
  const auto dir = std::filesystem::temp_directory_path() / ("atomic_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "x.bin";
  write_file_atomically(file, std::string_view("first"));
  write_file_atomically(file, std::string_view("second"));
  EXPECT_EQ(read_file(file), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, ErrorsNameThePath) {
  try {
    (void)read_file("/nonexistent/dir/file.bin");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/file.bin"), std::string::npos);
  }
  EXPECT_THROW(write_file_atomically("/nonexistent/dir/file.bin", std::string_view("x")), std::runtime_error);
}

}  // namespace
}  // namespace surveyor
