// The safetensors reader refuses every malformed file with a message naming the tensor and the problem.
#include "common/nn/io/safetensors.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace surveyor::nn {
namespace {

// A file from a literal header and `data_bytes` bytes of data.
std::string file_with(const std::string& header, std::size_t data_bytes) {
  std::string out(8, '\0');
  const std::uint64_t n = header.size();
  std::memcpy(out.data(), &n, 8);
  return out + header + std::string(data_bytes, '\x01');
}

// Expects the reader to refuse `bytes` with a message containing every one of `fragments`.
void expect_refused(const std::string& bytes, std::initializer_list<const char*> fragments) {
  try {
    SafetensorsReader reader(bytes, "test.safetensors");
    ADD_FAILURE() << "accepted a malformed file";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("test.safetensors"), std::string::npos) << message;
    for (const char* fragment : fragments) EXPECT_NE(message.find(fragment), std::string::npos) << message;
  }
}

TEST(Safetensors, RoundTripKeepsTensorsMetadataAndLayout) {
  SafetensorsWriter writer;
  const std::vector<float> a{1.0f, -2.5f, 3.25f, 0.0f, 5.0f, 6.0f};
  const std::vector<float> b{7.0f};
  writer.add_f32("layer.weight", {2, 3}, a);
  writer.add_f32("layer.bias", {1}, b);
  writer.set_metadata("model.kind", "test");
  const std::string bytes = writer.serialize();
  std::uint64_t header = 0;
  std::memcpy(&header, bytes.data(), 8);
  EXPECT_EQ((8 + header) % 8, 0u);  // data 8-byte aligned
  EXPECT_EQ(bytes.size(), 8 + header + 7 * 4);
  const SafetensorsReader reader(bytes, "mem");
  EXPECT_EQ(reader.metadata().at("model.kind"), "test");
  ASSERT_EQ(reader.tensors().size(), 2u);
  const std::vector<std::int64_t> shape{2, 3};
  EXPECT_EQ(reader.read_f32("layer.weight", shape), a);
  EXPECT_EQ(reader.find("layer.bias")->begin, 24u);
}

TEST(Safetensors, RefusesTruncatedFiles) {
  SafetensorsWriter writer;
  const std::vector<float> a(10, 1.0f);
  writer.add_f32("w", {10}, a);
  const std::string bytes = writer.serialize();
  expect_refused(bytes.substr(0, 5), {"too short"});
  expect_refused(bytes.substr(0, 20), {"header length", "runs past the end"});
  expect_refused(bytes.substr(0, bytes.size() - 4), {"tensor 'w'", "run past", "truncated"});
}

TEST(Safetensors, RefusesBadHeaderLengthsAndJson) {
  std::string huge(8, '\0');
  const std::uint64_t n = 1ULL << 40;
  std::memcpy(huge.data(), &n, 8);
  expect_refused(huge + "{}", {"header length", "outside"});
  expect_refused(file_with("{\"w\": {\"dtype\": \"F32\",", 0), {"not valid JSON"});
  expect_refused(file_with("[1, 2]", 0), {"not a JSON object"});
  expect_refused(file_with(R"({"w": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]},
                               "w": {"dtype": "F32", "shape": [1], "data_offsets": [4, 8]}})",
                           8),
                 {"duplicate key 'w'"});
  expect_refused(file_with(R"({"__metadata__": {"step": 5}})", 0), {"metadata 'step' is not a string"});
}

TEST(Safetensors, RefusesBadEntries) {
  expect_refused(file_with(R"({"w": {"dtype": "Q7", "shape": [1], "data_offsets": [0, 4]}})", 4),
                 {"tensor 'w'", "unknown dtype 'Q7'"});
  expect_refused(file_with(R"({"w": {"dtype": "F32", "shape": [-1], "data_offsets": [0, 4]}})", 4),
                 {"tensor 'w'", "shape entries"});
  expect_refused(file_with(R"({"w": {"dtype": "F32", "shape": [2, 3], "data_offsets": [0, 20]}})", 20),
                 {"tensor 'w'", "hold 20 bytes", "needs 24"});
  expect_refused(file_with(R"({"w": {"dtype": "F32", "shape": [1], "data_offsets": [4, 0]}})", 4),
                 {"tensor 'w'", "end before they begin"});
  expect_refused(file_with(R"({"w": {"dtype": "F32", "shape": [1], "offsets": [0, 4]}})", 4),
                 {"tensor 'w'", "unknown key 'offsets'"});
  expect_refused(file_with(R"({"w": {"dtype": "F32", "shape": [1]}})", 4), {"tensor 'w'", "data_offsets"});
}

TEST(Safetensors, RefusesOverlapsGapsAndTrailingBytes) {
  expect_refused(file_with(R"({"a": {"dtype": "F32", "shape": [2], "data_offsets": [0, 8]},
                               "b": {"dtype": "F32", "shape": [1], "data_offsets": [4, 8]}})",
                           8),
                 {"tensor 'b'", "overlap tensor 'a'"});
  expect_refused(file_with(R"({"a": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]},
                               "b": {"dtype": "F32", "shape": [1], "data_offsets": [8, 12]}})",
                           12),
                 {"tensor 'b'", "gap"});
  expect_refused(file_with(R"({"a": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]}})", 12),
                 {"8 bytes after the last tensor"});
  expect_refused(file_with(R"({"a": {"dtype": "F32", "shape": [4], "data_offsets": [0, 16]}})", 8),
                 {"tensor 'a'", "run past"});
}

TEST(Safetensors, TypedReadNamesTheTensorOnWrongShapeDtypeOrAbsence) {
  SafetensorsWriter writer;
  const std::vector<float> a(6, 1.0f);
  const std::vector<std::byte> raw(6);
  writer.add_f32("w", {2, 3}, a);
  writer.add("mask", DType::kU8, {6}, raw);
  const SafetensorsReader reader(writer.serialize(), "test.safetensors");
  const std::vector<std::int64_t> wrong{3, 2};
  const std::vector<std::int64_t> six{6};
  try {
    (void)reader.read_f32("w", wrong);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tensor 'w' has shape [2, 3], expected [3, 2]"), std::string::npos)
        << e.what();
  }
  try {
    (void)reader.read_f32("mask", six);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tensor 'mask' has dtype U8, expected F32"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)reader.read_f32("absent", six), std::runtime_error);
}

}  // namespace
}  // namespace surveyor::nn
