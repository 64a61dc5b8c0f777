#pragma once
// The safetensors file layout (https://github.com/huggingface/safetensors), read and written without
// dependencies so PyTorch / NumPy users can load Surveyor weights:
//
//   [8 bytes]  N, the header length, unsigned little-endian
//   [N bytes]  JSON: {"__metadata__": {"key": "value", ...},
//                     "<tensor>": {"dtype": "F32", "shape": [d0, d1, ...], "data_offsets": [begin, end]}, ...}
//              padded with spaces so the data starts 8-byte aligned
//   [rest]     the tensors' bytes, little-endian, row-major; offsets are relative to the start of this part
//
// The reader trusts nothing: it checks the header length against the file and a 100 MB cap, the JSON, every
// entry's keys, dtype, shape and offsets (in range, sized dtype x shape, contiguous: no gap, no overlap, no
// trailing bytes), and names the tensor and the problem when it refuses a file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace surveyor::nn {

enum class DType { kBool, kU8, kI8, kI16, kU16, kF16, kBF16, kI32, kU32, kF32, kF64, kI64, kU64 };

[[nodiscard]] std::string_view dtype_name(DType dtype);  // "F32"
[[nodiscard]] std::size_t dtype_size(DType dtype);       // bytes per element

using Metadata = std::map<std::string, std::string>;

struct TensorEntry {
  std::string name;
  DType dtype = DType::kF32;
  std::vector<std::int64_t> shape;
  std::size_t begin = 0;  // byte offsets into the data section
  std::size_t end = 0;

  [[nodiscard]] std::int64_t elements() const;
};

// Largest header accepted (the reference implementation's limit).
inline constexpr std::uint64_t kMaxSafetensorsHeader = 100'000'000;

class SafetensorsReader {
 public:
  // Parses and validates `bytes`; `source` (a file name) prefixes every error message.
  // Throws std::runtime_error.
  SafetensorsReader(std::string bytes, std::string source);
  [[nodiscard]] static SafetensorsReader from_file(const std::filesystem::path& path);

  [[nodiscard]] const Metadata& metadata() const { return metadata_; }
  [[nodiscard]] const std::vector<TensorEntry>& tensors() const { return tensors_; }  // by offset
  [[nodiscard]] const TensorEntry* find(std::string_view name) const;
  [[nodiscard]] const std::string& source() const { return source_; }

  // The raw bytes of one tensor.
  [[nodiscard]] std::span<const std::byte> bytes(const TensorEntry& entry) const;
  // Copies float32 tensor `name` into `out`, after checking it exists, is F32 and has `shape` exactly.
  // Throws std::runtime_error naming the file, the tensor and what differs.
  void read_f32(std::string_view name, std::span<const std::int64_t> shape, std::span<float> out) const;
  [[nodiscard]] std::vector<float> read_f32(std::string_view name, std::span<const std::int64_t> shape) const;

 private:
  std::string source_;
  std::string bytes_;
  std::size_t data_begin_ = 0;
  Metadata metadata_;
  std::vector<TensorEntry> tensors_;
};

class SafetensorsWriter {
 public:
  // Tensors are laid out in the order they are added. Names must be unique and not "__metadata__".
  void add(std::string name, DType dtype, std::vector<std::int64_t> shape, std::span<const std::byte> data);
  void add_f32(std::string name, std::vector<std::int64_t> shape, std::span<const float> data);
  void set_metadata(std::string key, std::string value) { metadata_[std::move(key)] = std::move(value); }

  [[nodiscard]] std::string serialize() const;
  // serialize(), written atomically (temporary file, fsync, rename).
  void write(const std::filesystem::path& path) const;

 private:
  struct Pending {
    TensorEntry entry;
    std::vector<std::byte> data;
  };
  std::vector<Pending> tensors_;
  Metadata metadata_;
};

// The shape as "[2, 3]" for messages.
[[nodiscard]] std::string shape_string(std::span<const std::int64_t> shape);

}  // namespace surveyor::nn
