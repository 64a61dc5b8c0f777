#include "common/models/map_predictor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>
#include <vector>

#include "common/nn/losses/bce.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/optim/schedule.hpp"
#include "tests/support/gradcheck.hpp"
#include "tests/support/reference_net.hpp"

namespace surveyor::models {
namespace {

MapPredictorConfig small_config(int side) {
  return {.channels = {8, 16, 16, 24}, .strides = {1, 2, 1, 2}, .height = side, .width = side};
}

TEST(MapPredictor, DefaultIsElevenPlusElevenLayersWithSkipsAndKeepsTheInputSize) {
  MapPredictor net({});
  EXPECT_EQ(net.config().depth(), 11);
  EXPECT_EQ(net.config().total_stride(), 32);
  int convs = 0, deconvs = 0, adds = 0;
  for (int i = 1; i < net.graph().size(); ++i) {
    const std::string kind = net.graph().layer(i).kind();
    convs += kind == "conv2d";
    deconvs += kind == "conv_transpose2d";
    adds += kind == "add";
  }
  EXPECT_EQ(convs, 11);
  EXPECT_EQ(deconvs, 11);
  EXPECT_EQ(adds, 10);  // every encoder layer but the last (whose output is the decoder's input)
  EXPECT_EQ(net.graph().output_shape(), (nn::Shape{64, 64, 1}));
  EXPECT_EQ(net.padded(62), 64);    // d1 maps (62 x 64)
  EXPECT_EQ(net.padded(100), 128);  // the largest d2 maps
  net.initialize(1);
  nn::Tensor x(1, {128, 96, 3});  // any multiple of the total stride runs on the same weights
  x.set_zero();
  EXPECT_EQ(net.forward(x).shape(), (nn::Shape{128, 96, 1}));
}

TEST(MapPredictor, EncodesCellCodesOneHotAndPadsWithZeros) {
  MapPredictor net(small_config(8));
  const std::vector<std::uint8_t> cells{kCellFree,  kCellUnknown, kCellObstacle,
                                        kCellAgent, kCellFree,    kCellUnknown};  // 2 x 3
  nn::Tensor x;
  net.encode(cells, 1, 2, 3, x);
  ASSERT_EQ(x.shape(), (nn::Shape{4, 4, 3}));  // padded to the total stride 4
  const int expected_channel[6] = {0, 2, 1, 0, 0, 2};
  for (int i = 0; i < 6; ++i) {
    for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(x.at(0, i / 3, i % 3, ch), ch == expected_channel[i] ? 1.0f : 0.0f) << i;
  }
  for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(x.at(0, 3, 3, ch), 0.0f);  // padding
  std::vector<std::uint8_t> mask;
  net.valid_mask(1, 2, 3, mask);
  EXPECT_EQ(mask, (std::vector<std::uint8_t>{1, 1, 1, 0, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
  const std::vector<std::uint8_t> bad{7};
  EXPECT_THROW(net.encode(bad, 1, 1, 1, x), std::invalid_argument);
}

TEST(MapPredictor, WholeModelGradientsMatchFiniteDifferencesOfADoublePrecisionReference) {
  // Every parameter and input entry, against a double-precision forward written from the layer definitions
  // (tests/support/reference_net.hpp), which also checks the float forward. A float32 check at eps 1e-3
  // cannot do this reliably: each decoder bias here feeds up to 2 x 8 x 16 ReLU units, and some unit's kink
  // within eps shifts the quotient (the old check failed at dec3.bias[0], analytic -0.934, numeric -1.000,
  // while the reference agrees with -0.934 to 1e-5).
  for (const auto& [height, width, seed] : {std::tuple{8, 8, 2}, std::tuple{16, 8, 3}}) {
    MapPredictor net({.channels = {4, 6, 6}, .strides = {1, 2, 2}, .height = 8, .width = 8});
    net.initialize(static_cast<std::uint64_t>(seed));
    nn::Rng rng(static_cast<std::uint64_t>(seed) + 10);
    for (std::size_t p = 0; p < net.parameters().layout().size(); ++p) {  // trained nets have non-zero biases
      if (net.parameters().layout()[p].name.ends_with(".bias")) {
        testing::fill_uniform(net.parameters().value(static_cast<int>(p)), rng, -0.1f, 0.1f);
      }
    }
    nn::Tensor x(2, {height, width, 3});
    testing::fill_uniform(x, rng, 0.0f, 1.0f);
    const auto result = testing::check_graph_against_reference(net.graph(), x, static_cast<std::uint64_t>(seed) + 20);
    EXPECT_TRUE(result.ok(testing::kReferenceTolerance)) << height << "x" << width << ": " << result.describe();
    EXPECT_GT(result.checked, 1600u);
  }
}

// A fixed synthetic map family on 16 x 16: an outer wall, one vertical wall with a 3-cell door and one
// horizontal wall on one side of it; observations reveal the cells near a few random points.
struct SyntheticMaps {
  std::vector<std::uint8_t> observed;  // cell codes
  std::vector<float> truth;            // 1 = obstacle
};

SyntheticMaps make_maps(int count, std::uint64_t seed) {
  constexpr int kSide = 16;
  nn::Rng rng(seed);
  SyntheticMaps maps;
  for (int m = 0; m < count; ++m) {
    std::vector<float> wall(kSide * kSide, 0.0f);
    const int vx = 4 + static_cast<int>(rng.next() % 8);
    const int door = 2 + static_cast<int>(rng.next() % 10);
    const int hy = 3 + static_cast<int>(rng.next() % 10);
    const bool left = rng.next() % 2 == 0;
    for (int y = 0; y < kSide; ++y)
      for (int x = 0; x < kSide; ++x) {
        const bool border = x == 0 || y == 0 || x == kSide - 1 || y == kSide - 1;
        const bool vertical = x == vx && (y < door || y >= door + 3);
        const bool horizontal = y == hy && (left ? x < vx : x > vx) && (x % 7 != 3);
        wall[static_cast<std::size_t>(y * kSide + x)] = border || vertical || horizontal ? 1.0f : 0.0f;
      }
    std::vector<std::uint8_t> seen(kSide * kSide, kCellUnknown);
    for (int p = 0; p < 4; ++p) {
      const int cx = static_cast<int>(rng.next() % kSide);
      const int cy = static_cast<int>(rng.next() % kSide);
      for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x) {
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > 25) continue;
          const auto i = static_cast<std::size_t>(y * kSide + x);
          seen[i] = wall[i] > 0.5f ? kCellObstacle : kCellFree;
        }
    }
    maps.observed.insert(maps.observed.end(), seen.begin(), seen.end());
    maps.truth.insert(maps.truth.end(), wall.begin(), wall.end());
  }
  return maps;
}

// BCE of the per-cell obstacle frequency of `train` on the cells of `valid` that are unobserved: the best a
// predictor can do there without looking at the observation.
double prior_baseline_on_unknown_cells(const SyntheticMaps& train, const SyntheticMaps& valid, int cells) {
  const auto n = static_cast<std::size_t>(cells);
  std::vector<double> prior(n, 0.0);
  for (std::size_t i = 0; i < train.truth.size(); ++i) prior[i % n] += train.truth[i];
  const double count = static_cast<double>(train.truth.size()) / static_cast<double>(n);  // maps in `train`
  double sum = 0.0;
  int unknown = 0;
  for (std::size_t i = 0; i < valid.truth.size(); ++i) {
    if (valid.observed[i] != kCellUnknown) continue;
    const double p = std::clamp(prior[i % n] / count, 1e-3, 1.0 - 1e-3);
    sum -= valid.truth[i] > 0.5f ? std::log(p) : std::log(1.0 - p);
    ++unknown;
  }
  return sum / unknown;
}

TEST(MapPredictor, LearnsToCompletePartiallyObservedMapsValidationLossFallsTenfold) {
  // 2048 training maps, 600 Adam steps of 32 with the learning rate annealed to zero, judged on 64 held-out
  // maps. (With 256 training maps the net memorised them: validation BCE bottomed out near 0.045 after
  // 150 steps and rose again to 0.069 by step 600, while the training BCE fell to 0.007.) Deterministic:
  // fixed seeds, and the kernels give the same bits at any thread count.
  constexpr int kSide = 16;
  constexpr int kSteps = 600;
  constexpr float kLr = 3e-3f;
  const SyntheticMaps train = make_maps(2048, 1);
  const SyntheticMaps valid = make_maps(64, 2);
  MapPredictor net(small_config(kSide), 2);
  net.initialize(3);
  nn::Adam adam(net.parameters(), {.lr = kLr});
  nn::Tensor input, targets, grad;
  std::vector<std::uint8_t> unknown;
  auto loss_on = [&](const SyntheticMaps& maps, int first, int count, bool learn, bool unknown_only = false) {
    const std::size_t cells = kSide * kSide;
    const auto observed =
        std::span(maps.observed)
            .subspan(static_cast<std::size_t>(first) * cells, static_cast<std::size_t>(count) * cells);
    net.encode(observed, count, kSide, kSide, input);
    targets.resize(count, {kSide, kSide, 1});
    std::copy_n(maps.truth.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(first) * cells),
                static_cast<std::size_t>(count) * cells, targets.data());
    unknown.resize(observed.size());
    std::transform(observed.begin(), observed.end(), unknown.begin(),
                   [](std::uint8_t c) { return c == kCellUnknown ? 1 : 0; });
    nn::BceOptions options;
    if (unknown_only) options.mask = unknown;
    const nn::Tensor& logits = net.forward(input);
    const double loss = nn::bce_with_logits(logits, targets, grad, options);
    if (learn) {
      net.parameters().zero_grads();
      net.backward(grad);
      adam.step(net.parameters());
    }
    return loss;
  };
  const double before = loss_on(valid, 0, 64, false);
  for (int step = 0; step < kSteps; ++step) {
    adam.set_lr(nn::linear_anneal(kLr, step + 1, kSteps));
    loss_on(train, (step * 32) % 2048, 32, true);
  }
  const double after = loss_on(valid, 0, 64, false);
  EXPECT_LT(after * 10.0, before) << "validation BCE " << before << " -> " << after;
  // Copying the observed cells is not enough: on the unobserved cells the net must beat the per-cell
  // prior by a clear margin, i.e. infer walls from their visible parts (measured: 0.086 against 0.148).
  const double on_unknown = loss_on(valid, 0, 64, false, true);
  const double prior = prior_baseline_on_unknown_cells(train, valid, kSide * kSide);
  EXPECT_LT(on_unknown, 0.75 * prior) << "BCE on unobserved cells " << on_unknown << ", per-cell prior " << prior;
}

TEST(MapPredictor, ForwardAndBackwardAreBitIdenticalAcrossThreadCounts) {
  std::vector<std::vector<float>> grads;
  for (int threads : {1, 2}) {
    MapPredictor net(small_config(32), threads);
    net.initialize(4);
    nn::Tensor x(4, {32, 32, 3});
    nn::Rng rng(5);
    testing::fill_uniform(x, rng, 0.0f, 1.0f);
    const nn::Tensor& y = net.forward(x);
    nn::Tensor g = y;
    net.parameters().zero_grads();
    net.backward(g);
    grads.emplace_back(net.parameters().grads().begin(), net.parameters().grads().end());
  }
  EXPECT_EQ(std::memcmp(grads[0].data(), grads[1].data(), grads[0].size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace surveyor::models
