// Fuzz target: safetensors checkpoints (common/nn/io/safetensors.hpp), a whole file's bytes. An accepted
// file must give every tensor's bytes inside the file, read back as F32 where it says F32, and survive a
// write/read round trip with the same entries and metadata.
#include <algorithm>
#include <optional>
#include <stdexcept>

#include "common/nn/io/safetensors.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace surveyor;
  const std::string source = "fuzz.safetensors";
  std::optional<nn::SafetensorsReader> reader;
  try {
    reader.emplace(std::string(reinterpret_cast<const char*>(data), size), source);
  } catch (const std::runtime_error& e) {
    fuzz::expect_names_source(e, source);
    return 0;
  }
  fuzz::note("accepted: " + std::to_string(reader->tensors().size()) + " tensors");
  nn::SafetensorsWriter writer;
  for (const auto& [key, value] : reader->metadata()) writer.set_metadata(key, value);
  for (const nn::TensorEntry& t : reader->tensors()) {
    const std::span<const std::byte> bytes = reader->bytes(t);
    if (bytes.size() != t.end - t.begin ||
        bytes.size() != static_cast<std::size_t>(t.elements()) * nn::dtype_size(t.dtype)) {
      fuzz::fuzz_fail("tensor '" + t.name + "' bytes do not match its dtype and shape");
    }
    if (t.dtype == nn::DType::kF32) (void)reader->read_f32(t.name, t.shape);
    writer.add(t.name, t.dtype, t.shape, bytes);
  }
  const nn::SafetensorsReader back(writer.serialize(), source);
  if (back.metadata() != reader->metadata() || back.tensors().size() != reader->tensors().size()) {
    fuzz::fuzz_fail("safetensors header changed in a write/read round trip");
  }
  for (const nn::TensorEntry& t : reader->tensors()) {
    const nn::TensorEntry* u = back.find(t.name);
    if (u == nullptr || u->dtype != t.dtype || u->shape != t.shape) fuzz::fuzz_fail("tensor '" + t.name + "' changed");
    const auto a = reader->bytes(t);
    const auto b = back.bytes(*u);
    if (!std::equal(a.begin(), a.end(), b.begin(), b.end())) fuzz::fuzz_fail("tensor '" + t.name + "' data changed");
  }
  return 0;
}
