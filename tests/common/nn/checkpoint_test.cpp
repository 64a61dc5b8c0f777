// Checkpoints: bit-exact round trips with optimiser state, refusal of mismatched or damaged files with a
// message naming the tensor, and the documented Python reader (docs/NN.md) reading what we write.
#include "common/nn/io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/nn/layers/conv2d.hpp"
#include "common/nn/layers/linear.hpp"
#include "common/util/atomic_file.hpp"
#include "tests/common/nn/layer_testing.hpp"

namespace surveyor::nn {
namespace {

namespace fs = std::filesystem;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / fmt::format("surveyor_ckpt_{}_{}", ::getpid(),
                                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // conv (2 -> 3 channels) then a linear head of `outputs` units, random weights.
  static std::unique_ptr<Graph> model(int outputs, std::uint64_t seed) {
    auto g = std::make_unique<Graph>(Shape{6, 6, 2});
    const int c =
        g->add("conv", Conv2d({.in_channels = 2, .out_channels = 3, .kernel = 3, .stride = 2}), {Graph::kInput});
    g->add("fc", Linear({.in_features = 12, .out_features = outputs}), {c});
    g->finalize();
    Rng rng(seed);
    testing::fill_parameters(g->parameters(), rng);
    return g;
  }

  static void expect_load_error(const fs::path& path, ParameterStore& params,
                                std::initializer_list<const char*> fragments) {
    const std::vector<float> before(params.values().begin(), params.values().end());
    try {
      (void)load_checkpoint(path, params, nullptr);
      ADD_FAILURE() << "accepted " << path;
    } catch (const std::runtime_error& e) {
      for (const char* f : fragments) EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::equal(before.begin(), before.end(), params.values().begin()))
        << "a refused load changed the model";
  }

  fs::path dir_;
};

TEST_F(CheckpointTest, SaveThenLoadIsBitExactIncludingAdamState) {
  auto a = model(5, 1);
  Adam adam(a->parameters(), {.lr = 1e-3f});
  Rng rng(2);
  for (int step = 0; step < 3; ++step) {
    testing::fill_parameters(a->parameters(), rng, -1.0f, 1.0f, true);
    adam.step(a->parameters());
  }
  const fs::path path = dir_ / "model.safetensors";
  save_checkpoint(path, a->parameters(), &adam, {{"model.kind", "test"}, {"counters.updates", "3"}});

  auto b = model(5, 99);
  Adam restored(b->parameters(), adam_config_from(read_checkpoint_metadata(path)));
  const auto loaded = load_checkpoint(path, b->parameters(), &restored);
  EXPECT_TRUE(loaded.has_optimizer);
  EXPECT_EQ(loaded.metadata.at("model.kind"), "test");
  EXPECT_EQ(loaded.metadata.at("counters.updates"), "3");
  EXPECT_EQ(loaded.metadata.at("surveyor.format_version"), "1");
  auto same = [](std::span<const float> x, std::span<const float> y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size_bytes()) == 0;
  };
  EXPECT_TRUE(same(a->parameters().values(), b->parameters().values()));
  EXPECT_TRUE(same(adam.m(), restored.m()));
  EXPECT_TRUE(same(adam.v(), restored.v()));
  EXPECT_EQ(restored.steps(), 3);
  // and re-saving the restored model reproduces the file byte for byte
  EXPECT_EQ(serialize_checkpoint(b->parameters(), &restored, {{"model.kind", "test"}, {"counters.updates", "3"}}),
            read_file(path));
}

TEST_F(CheckpointTest, RefusesAWrongShapeNamingTheTensor) {
  const fs::path path = dir_ / "five.safetensors";
  save_checkpoint(path, model(5, 1)->parameters(), nullptr, {});
  auto six = model(6, 2);
  expect_load_error(path, six->parameters(),
                    {"five.safetensors", "tensor 'fc.weight' has shape [12, 5], expected [12, 6]"});
}

TEST_F(CheckpointTest, RefusesAWrongDtypeMissingOrUnexpectedTensors) {
  auto g = model(5, 1);
  const auto& layout = g->parameters().layout();
  auto write_variant = [&](const std::string& file, const std::string& skip, const std::string& as_f64,
                           const std::string& extra) {
    SafetensorsWriter w;
    w.set_metadata("surveyor.format_version", "1");
    for (std::size_t i = 0; i < layout.size(); ++i) {
      const auto& p = layout[i];
      if (p.name == skip) continue;
      std::vector<std::int64_t> shape(p.shape.begin(), p.shape.end());
      if (p.name == as_f64) {
        std::vector<double> d(p.size, 1.0);
        w.add(p.name, DType::kF64, shape, std::as_bytes(std::span<const double>(d)));
      } else {
        w.add_f32(p.name, shape, g->parameters().value(static_cast<int>(i)));
      }
    }
    if (!extra.empty()) {
      const std::vector<float> one{1.0f};
      w.add_f32(extra, {1}, one);
    }
    w.write(dir_ / file);
    return dir_ / file;
  };
  auto target = model(5, 3);
  expect_load_error(write_variant("dtype.safetensors", "", "conv.bias", ""), target->parameters(),
                    {"tensor 'conv.bias' has dtype F64, expected F32"});
  expect_load_error(write_variant("missing.safetensors", "fc.bias", "", ""), target->parameters(),
                    {"tensor 'fc.bias' is missing"});
  expect_load_error(write_variant("extra.safetensors", "", "", "fc.scale"), target->parameters(),
                    {"unexpected tensor 'fc.scale'"});
}

TEST_F(CheckpointTest, RefusesCorruptedTruncatedAndForeignFiles) {
  auto g = model(5, 1);
  const fs::path path = dir_ / "good.safetensors";
  save_checkpoint(path, g->parameters(), nullptr, {});
  const std::string good = read_file(path);

  std::string corrupted = good;
  const auto at = corrupted.find("data_offsets");
  corrupted.replace(at, 12, "data_offsetz");  // a damaged byte in the header
  write_file_atomically(dir_ / "corrupted.safetensors", corrupted);
  expect_load_error(dir_ / "corrupted.safetensors", g->parameters(), {"unknown key 'data_offsetz'"});

  write_file_atomically(dir_ / "truncated.safetensors", std::string_view(good).substr(0, good.size() - 10));
  expect_load_error(dir_ / "truncated.safetensors", g->parameters(), {"truncated"});

  SafetensorsWriter foreign;  // a valid safetensors file that Surveyor did not write
  const std::vector<float> one{1.0f};
  foreign.add_f32("x", {1}, one);
  foreign.write(dir_ / "foreign.safetensors");
  expect_load_error(dir_ / "foreign.safetensors", g->parameters(), {"not a Surveyor checkpoint"});
}

// The first ```python block of docs/NN.md.
std::string documented_python_reader() {
  const std::string doc = read_file(fs::path(SURVEYOR_TEST_SOURCE_DIR) / "docs" / "NN.md");
  const auto begin = doc.find("```python\n");
  if (begin == std::string::npos) return {};
  const auto end = doc.find("```", begin + 10);
  return doc.substr(begin + 10, end - begin - 10);
}

TEST_F(CheckpointTest, TheDocumentedPythonReaderLoadsOurFiles) {
  if (std::system("python3 -c pass > /dev/null 2>&1") != 0) GTEST_SKIP() << "python3 not installed";
  const std::string script = documented_python_reader();
  ASSERT_FALSE(script.empty()) << "no ```python block in docs/NN.md";
  write_file_atomically(dir_ / "reader.py", script);
  auto g = model(5, 1);
  const fs::path path = dir_ / "model.safetensors";
  save_checkpoint(path, g->parameters(), nullptr, {{"model.kind", "unit-test"}});
  const std::string command =
      fmt::format("python3 {} {} > {} 2>&1", (dir_ / "reader.py").string(), path.string(), (dir_ / "out.txt").string());
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir_ / "out.txt");
  const std::string out = read_file(dir_ / "out.txt");
  EXPECT_NE(out.find("model.kind: unit-test"), std::string::npos) << out;
  const auto w = g->layer_as<Linear>(2).weight();
  const std::string expected =
      fmt::format("fc.weight F32 [12, 5] ['{:.6g}', '{:.6g}', '{:.6g}']", static_cast<double>(w.value[0]),
                  static_cast<double>(w.value[1]), static_cast<double>(w.value[2]));
  EXPECT_NE(out.find(expected), std::string::npos) << "expected line: " << expected << "\noutput:\n" << out;
}

}  // namespace
}  // namespace surveyor::nn
