#pragma once
// Crash-safe file replacement: write to a temporary file beside the target, fsync it, rename it over the
// target, fsync the directory. A reader sees either the old file or the complete new one, never a torn one.
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace surveyor {

// Throws std::runtime_error naming `path` and the failing system call.
void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> data);
void write_file_atomically(const std::filesystem::path& path, std::string_view data);

// Reads a whole file; throws std::runtime_error naming `path` if it is missing or unreadable.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);

}  // namespace surveyor
