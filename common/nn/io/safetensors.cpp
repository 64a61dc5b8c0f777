#include "common/nn/io/safetensors.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/util/atomic_file.hpp"

namespace surveyor::nn {
namespace {

// Raw tensor bytes are copied as they lie in memory; the format is little-endian.
static_assert(std::endian::native == std::endian::little, "safetensors I/O assumes a little-endian host");

struct DTypeInfo {
  DType dtype;
  std::string_view name;
  std::size_t size;
};
constexpr std::array<DTypeInfo, 13> kDTypes{{{DType::kBool, "BOOL", 1},
                                             {DType::kU8, "U8", 1},
                                             {DType::kI8, "I8", 1},
                                             {DType::kI16, "I16", 2},
                                             {DType::kU16, "U16", 2},
                                             {DType::kF16, "F16", 2},
                                             {DType::kBF16, "BF16", 2},
                                             {DType::kI32, "I32", 4},
                                             {DType::kU32, "U32", 4},
                                             {DType::kF32, "F32", 4},
                                             {DType::kF64, "F64", 8},
                                             {DType::kI64, "I64", 8},
                                             {DType::kU64, "U64", 8}}};

const DTypeInfo& info(DType dtype) {
  for (const auto& d : kDTypes) {
    if (d.dtype == dtype) return d;
  }
  throw std::logic_error("unknown DType");
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(fmt::format("safetensors file {}: {}", source, what));
}

// The JSON header with duplicate keys refused (nlohmann would silently keep the last one).
nlohmann::json parse_header(std::string_view text, const std::string& source) {
  std::vector<std::set<std::string>> open_objects;
  auto callback = [&](int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) open_objects.emplace_back();
    if (event == Event::object_end && !open_objects.empty()) open_objects.pop_back();
    if (event == Event::key && !open_objects.empty()) {
      const auto key = parsed.get<std::string>();
      if (!open_objects.back().insert(key).second) fail(source, fmt::format("duplicate key '{}' in the header", key));
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), callback);
  } catch (const nlohmann::json::exception& e) {
    fail(source, fmt::format("header is not valid JSON ({})", e.what()));
  }
}

std::int64_t element_count(const std::vector<std::int64_t>& shape) {
  std::int64_t n = 1;
  for (std::int64_t d : shape) {
    if (d != 0 && n > (std::int64_t{1} << 50) / d) return -1;  // absurdly large: reported by the caller
    n *= d;
  }
  return n;
}

TensorEntry parse_entry(const std::string& name, const nlohmann::json& j, const std::string& source) {
  const std::string where = fmt::format("tensor '{}'", name);
  if (name.empty()) fail(source, "a tensor has an empty name");
  if (!j.is_object()) fail(source, where + ": entry is not an object");
  for (const auto& [key, value] : j.items()) {
    if (key != "dtype" && key != "shape" && key != "data_offsets")
      fail(source, fmt::format("{}: unknown key '{}'", where, key));
  }
  if (!j.contains("dtype") || !j.at("dtype").is_string()) fail(source, where + ": missing or non-string dtype");
  if (!j.contains("shape") || !j.at("shape").is_array()) fail(source, where + ": missing or non-array shape");
  if (!j.contains("data_offsets") || !j.at("data_offsets").is_array() || j.at("data_offsets").size() != 2) {
    fail(source, where + ": data_offsets must be [begin, end]");
  }
  TensorEntry e;
  e.name = name;
  const auto dtype = j.at("dtype").get<std::string>();
  const auto it = std::find_if(kDTypes.begin(), kDTypes.end(), [&](const DTypeInfo& d) { return d.name == dtype; });
  if (it == kDTypes.end()) fail(source, fmt::format("{}: unknown dtype '{}'", where, dtype));
  e.dtype = it->dtype;
  for (const auto& d : j.at("shape")) {
    if (!d.is_number_integer() || d.get<std::int64_t>() < 0)
      fail(source, where + ": shape entries must be integers >= 0");
    e.shape.push_back(d.get<std::int64_t>());
  }
  for (const auto& o : j.at("data_offsets")) {
    if (!o.is_number_integer() || o.get<std::int64_t>() < 0)
      fail(source, where + ": data_offsets must be integers >= 0");
  }
  e.begin = j.at("data_offsets")[0].get<std::size_t>();
  e.end = j.at("data_offsets")[1].get<std::size_t>();
  if (e.end < e.begin)
    fail(source, fmt::format("{}: data_offsets [{}, {}] end before they begin", where, e.begin, e.end));
  const std::int64_t n = element_count(e.shape);
  if (n < 0) fail(source, fmt::format("{}: shape {} is too large", where, shape_string(e.shape)));
  const std::size_t expected = static_cast<std::size_t>(n) * info(e.dtype).size;
  if (e.end - e.begin != expected) {
    fail(source, fmt::format("{}: data_offsets [{}, {}] hold {} bytes but shape {} of {} needs {}", where, e.begin,
                             e.end, e.end - e.begin, shape_string(e.shape), dtype, expected));
  }
  return e;
}

}  // namespace

std::string_view dtype_name(DType dtype) { return info(dtype).name; }
std::size_t dtype_size(DType dtype) { return info(dtype).size; }
std::int64_t TensorEntry::elements() const { return element_count(shape); }

std::string shape_string(std::span<const std::int64_t> shape) { return fmt::format("[{}]", fmt::join(shape, ", ")); }

SafetensorsReader::SafetensorsReader(std::string bytes, std::string source)
    : source_(std::move(source)), bytes_(std::move(bytes)) {
  if (bytes_.size() < 8) fail(source_, fmt::format("{} bytes, too short for the 8-byte header length", bytes_.size()));
  std::uint64_t header_length = 0;
  std::memcpy(&header_length, bytes_.data(), 8);
  if (header_length < 2 || header_length > kMaxSafetensorsHeader) {
    fail(source_, fmt::format("header length {} outside [2, {}]", header_length, kMaxSafetensorsHeader));
  }
  if (header_length > bytes_.size() - 8) {
    fail(source_, fmt::format("header length {} runs past the end of the {}-byte file (truncated?)", header_length,
                              bytes_.size()));
  }
  data_begin_ = 8 + static_cast<std::size_t>(header_length);
  const std::size_t data_size = bytes_.size() - data_begin_;
  const nlohmann::json header = parse_header(std::string_view(bytes_).substr(8, header_length), source_);
  if (!header.is_object()) fail(source_, "header is not a JSON object");
  for (const auto& [key, value] : header.items()) {
    if (key == "__metadata__") {
      if (!value.is_object()) fail(source_, "__metadata__ is not an object");
      for (const auto& [mk, mv] : value.items()) {
        if (!mv.is_string()) fail(source_, fmt::format("metadata '{}' is not a string", mk));
        metadata_[mk] = mv.get<std::string>();
      }
      continue;
    }
    tensors_.push_back(parse_entry(key, value, source_));
  }
  // The data section must be exactly the tensors, back to back: sort by offset and walk it.
  std::stable_sort(tensors_.begin(), tensors_.end(), [](const TensorEntry& a, const TensorEntry& b) {
    return a.begin != b.begin ? a.begin < b.begin : a.end < b.end;
  });
  std::size_t cursor = 0;
  const TensorEntry* previous = nullptr;
  for (const TensorEntry& e : tensors_) {
    if (e.end > data_size) {
      fail(source_, fmt::format("tensor '{}': data_offsets [{}, {}] run past the {}-byte data section (truncated?)",
                                e.name, e.begin, e.end, data_size));
    }
    if (e.begin < cursor) {
      fail(source_, fmt::format("tensor '{}': data_offsets [{}, {}] overlap tensor '{}' (ends at {})", e.name, e.begin,
                                e.end, previous->name, cursor));
    }
    if (e.begin > cursor) {
      fail(source_,
           fmt::format("tensor '{}': data_offsets begin at {} leaving a gap after byte {}", e.name, e.begin, cursor));
    }
    cursor = e.end;
    previous = &e;
  }
  if (cursor != data_size) {
    fail(source_, fmt::format("{} bytes after the last tensor (data section {} bytes, tensors cover {})",
                              data_size - cursor, data_size, cursor));
  }
}

SafetensorsReader SafetensorsReader::from_file(const std::filesystem::path& path) {
  return SafetensorsReader(read_file(path), path.string());
}

const TensorEntry* SafetensorsReader::find(std::string_view name) const {
  for (const auto& e : tensors_) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::span<const std::byte> SafetensorsReader::bytes(const TensorEntry& entry) const {
  return {reinterpret_cast<const std::byte*>(bytes_.data()) + data_begin_ + entry.begin, entry.end - entry.begin};
}

void SafetensorsReader::read_f32(std::string_view name, std::span<const std::int64_t> shape,
                                 std::span<float> out) const {
  const TensorEntry* e = find(name);
  if (e == nullptr) fail(source_, fmt::format("tensor '{}' is missing", name));
  if (e->dtype != DType::kF32) {
    fail(source_, fmt::format("tensor '{}' has dtype {}, expected F32", name, dtype_name(e->dtype)));
  }
  if (!std::equal(e->shape.begin(), e->shape.end(), shape.begin(), shape.end())) {
    fail(source_,
         fmt::format("tensor '{}' has shape {}, expected {}", name, shape_string(e->shape), shape_string(shape)));
  }
  if (out.size() != static_cast<std::size_t>(e->elements())) {
    throw std::invalid_argument(
        fmt::format("read_f32({}): output holds {} floats, tensor {}", name, out.size(), e->elements()));
  }
  std::memcpy(out.data(), bytes(*e).data(), out.size_bytes());
}

std::vector<float> SafetensorsReader::read_f32(std::string_view name, std::span<const std::int64_t> shape) const {
  std::vector<float> out(
      static_cast<std::size_t>(std::max<std::int64_t>(0, element_count({shape.begin(), shape.end()}))));
  read_f32(name, shape, out);
  return out;
}

void SafetensorsWriter::add(std::string name, DType dtype, std::vector<std::int64_t> shape,
                            std::span<const std::byte> data) {
  if (name.empty() || name == "__metadata__")
    throw std::invalid_argument(fmt::format("safetensors: bad tensor name '{}'", name));
  for (const auto& t : tensors_) {
    if (t.entry.name == name) throw std::invalid_argument(fmt::format("safetensors: duplicate tensor '{}'", name));
  }
  const std::int64_t n = element_count(shape);
  if (n < 0 || static_cast<std::size_t>(n) * dtype_size(dtype) != data.size()) {
    throw std::invalid_argument(fmt::format("safetensors: tensor '{}' shape {} of {} does not match {} bytes", name,
                                            shape_string(shape), dtype_name(dtype), data.size()));
  }
  const std::size_t begin = tensors_.empty() ? 0 : tensors_.back().entry.end;
  tensors_.push_back(Pending{TensorEntry{std::move(name), dtype, std::move(shape), begin, begin + data.size()},
                             std::vector<std::byte>(data.begin(), data.end())});
}

void SafetensorsWriter::add_f32(std::string name, std::vector<std::int64_t> shape, std::span<const float> data) {
  add(std::move(name), DType::kF32, std::move(shape), std::as_bytes(data));
}

std::string SafetensorsWriter::serialize() const {
  nlohmann::json header = nlohmann::json::object();
  if (!metadata_.empty()) header["__metadata__"] = metadata_;
  for (const auto& t : tensors_) {
    header[t.entry.name] = {
        {"dtype", dtype_name(t.entry.dtype)}, {"shape", t.entry.shape}, {"data_offsets", {t.entry.begin, t.entry.end}}};
  }
  std::string text = header.dump();
  while ((8 + text.size()) % 8 != 0) text.push_back(' ');  // data starts 8-byte aligned, as the reference does
  const std::uint64_t length = text.size();
  std::string out(8, '\0');
  std::memcpy(out.data(), &length, 8);
  out += text;
  for (const auto& t : tensors_) out.append(reinterpret_cast<const char*>(t.data.data()), t.data.size());
  return out;
}

void SafetensorsWriter::write(const std::filesystem::path& path) const { write_file_atomically(path, serialize()); }

}  // namespace surveyor::nn
