#include "common/nn/layers/conv2d.hpp"

#include <gtest/gtest.h>

#include "tests/common/nn/layer_testing.hpp"

namespace surveyor::nn {
namespace {

TEST(Conv2d, ForwardMatchesHandComputedSums) {
  // 3x3 single-channel input 1..9, 2x2 kernel [[1, 0], [0, 1]] (main diagonal), bias 0.5:
  // each output is top-left + bottom-right of its window, plus 0.5.
  auto graph = single_layer({3, 3, 1}, Conv2d({.in_channels = 1, .out_channels = 1, .kernel = 2}));
  auto& conv = graph->layer_as<Conv2d>(1);
  const float w[4] = {1, 0, 0, 1};
  std::copy_n(w, 4, conv.weight().value);
  conv.bias().value[0] = 0.5f;
  Tensor x(1, {3, 3, 1});
  for (int i = 0; i < 9; ++i) x.data()[i] = static_cast<float>(i + 1);
  const Tensor& y = graph->forward(x);
  ASSERT_EQ(y.shape(), (Shape{2, 2, 1}));
  EXPECT_FLOAT_EQ(y.at(0, 0, 0, 0), 1 + 5 + 0.5f);
  EXPECT_FLOAT_EQ(y.at(0, 0, 1, 0), 2 + 6 + 0.5f);
  EXPECT_FLOAT_EQ(y.at(0, 1, 0, 0), 4 + 8 + 0.5f);
  EXPECT_FLOAT_EQ(y.at(0, 1, 1, 0), 5 + 9 + 0.5f);
}

TEST(Conv2d, ForwardWithPaddingStrideAndChannels) {
  // 2 input channels, 2 output channels, 3x3 kernel, stride 2, padding 1 on a 3x3 image -> 2x2.
  // Output channel 0 sums input channel 0 over the window; channel 1 takes channel 1's centre, times 2.
  auto graph =
      single_layer({3, 3, 2}, Conv2d({.in_channels = 2, .out_channels = 2, .kernel = 3, .stride = 2, .padding = 1}));
  auto& conv = graph->layer_as<Conv2d>(1);
  std::fill_n(conv.weight().value, conv.weight().size, 0.0f);
  std::fill_n(conv.bias().value, 2, 0.0f);
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx) conv.weight().value[((ky * 3 + kx) * 2 + 0) * 2 + 0] = 1.0f;  // w[ky][kx][0][0]
  conv.weight().value[((1 * 3 + 1) * 2 + 1) * 2 + 1] = 2.0f;                                     // w[1][1][1][1]
  Tensor x(1, {3, 3, 2});
  for (int y = 0; y < 3; ++y)
    for (int xx = 0; xx < 3; ++xx) {
      x.at(0, y, xx, 0) = static_cast<float>(y * 3 + xx + 1);  // 1..9
      x.at(0, y, xx, 1) = static_cast<float>(10 * (y * 3 + xx + 1));
    }
  const Tensor& out = graph->forward(x);
  ASSERT_EQ(out.shape(), (Shape{2, 2, 2}));
  // Windows centred on (0,0), (0,2), (2,0), (2,2) of the image, clipped by the zero padding.
  EXPECT_FLOAT_EQ(out.at(0, 0, 0, 0), 1 + 2 + 4 + 5);
  EXPECT_FLOAT_EQ(out.at(0, 0, 1, 0), 2 + 3 + 5 + 6);
  EXPECT_FLOAT_EQ(out.at(0, 1, 0, 0), 4 + 5 + 7 + 8);
  EXPECT_FLOAT_EQ(out.at(0, 1, 1, 0), 5 + 6 + 8 + 9);
  EXPECT_FLOAT_EQ(out.at(0, 0, 0, 1), 2 * 10);
  EXPECT_FLOAT_EQ(out.at(0, 1, 1, 1), 2 * 90);
}

TEST(Conv2d, FusedReluClampsNegativeOutputs) {
  auto graph = single_layer(
      {1, 1, 1}, Conv2d({.in_channels = 1, .out_channels = 2, .kernel = 1, .activation = Activation::kRelu}));
  auto& conv = graph->layer_as<Conv2d>(1);
  conv.weight().value[0] = 1.0f;
  conv.weight().value[1] = -1.0f;
  conv.bias().value[0] = conv.bias().value[1] = 0.0f;
  Tensor x(1, {1, 1, 1});
  x.data()[0] = 3.0f;
  const Tensor& y = graph->forward(x);
  EXPECT_FLOAT_EQ(y.data()[0], 3.0f);
  EXPECT_FLOAT_EQ(y.data()[1], 0.0f);
}

TEST(Conv2d, GradientsMatchFiniteDifferencesWithPaddingAndStride) {
  auto graph =
      single_layer({7, 6, 3}, Conv2d({.in_channels = 3, .out_channels = 5, .kernel = 3, .stride = 2, .padding = 1}));
  Tensor x = random_tensor(2, {7, 6, 3}, 5);
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok()) << result.describe();
}

TEST(Conv2d, GradientsMatchFiniteDifferencesWithFusedRelu) {
  // Nature-CNN-like first layer: 8x8 kernel, stride 4, no padding.
  auto graph = single_layer(
      {16, 12, 2},
      Conv2d({.in_channels = 2, .out_channels = 4, .kernel = 8, .stride = 4, .activation = Activation::kRelu}));
  Tensor x = random_tensor(2, {16, 12, 2}, 6);
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok()) << result.describe();
}

TEST(Conv2d, RejectsInputWithWrongChannelCount) {
  Graph graph({5, 5, 2});
  EXPECT_THROW(graph.add("c", Conv2d({.in_channels = 3, .out_channels = 1}), {Graph::kInput}), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::nn
