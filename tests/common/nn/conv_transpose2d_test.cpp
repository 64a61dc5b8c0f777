#include "common/nn/layers/conv_transpose2d.hpp"

#include <gtest/gtest.h>

#include "common/nn/layers/conv2d.hpp"
#include "tests/common/nn/layer_testing.hpp"

namespace surveyor::nn {
namespace {

TEST(ConvTranspose2d, ForwardPlacesOneScaledKernelPerInputPixel) {
  // Kernel 2, stride 2: every input pixel v writes v * kernel into its own 2x2 block of the output.
  auto graph =
      single_layer({2, 2, 1}, ConvTranspose2d({.in_channels = 1, .out_channels = 1, .kernel = 2, .stride = 2}));
  auto& deconv = graph->layer_as<ConvTranspose2d>(1);
  const float w[4] = {1, 2, 3, 4};
  std::copy_n(w, 4, deconv.weight().value);
  deconv.bias().value[0] = 0.25f;
  Tensor x(1, {2, 2, 1});
  const float xs[4] = {1, 10, 100, 1000};
  std::copy_n(xs, 4, x.data());
  const Tensor& y = graph->forward(x);
  ASSERT_EQ(y.shape(), (Shape{4, 4, 1}));
  for (int iy = 0; iy < 2; ++iy)
    for (int ix = 0; ix < 2; ++ix)
      for (int ky = 0; ky < 2; ++ky)
        for (int kx = 0; kx < 2; ++kx)
          EXPECT_FLOAT_EQ(y.at(0, 2 * iy + ky, 2 * ix + kx, 0), xs[iy * 2 + ix] * w[ky * 2 + kx] + 0.25f);
}

TEST(ConvTranspose2d, OverlappingPatchesAddUp) {
  // Kernel 3, stride 1, padding 1 on a 1x2 image of ones with an all-ones kernel: output (1x2) pixel
  // values count how many input pixels' patches cover them (both cover both).
  auto graph =
      single_layer({1, 2, 1}, ConvTranspose2d({.in_channels = 1, .out_channels = 1, .kernel = 3, .padding = 1}));
  auto& deconv = graph->layer_as<ConvTranspose2d>(1);
  std::fill_n(deconv.weight().value, 9, 1.0f);
  deconv.bias().value[0] = 0.0f;
  Tensor x(1, {1, 2, 1});
  x.data()[0] = x.data()[1] = 1.0f;
  const Tensor& y = graph->forward(x);
  ASSERT_EQ(y.shape(), (Shape{1, 2, 1}));
  EXPECT_FLOAT_EQ(y.data()[0], 2.0f);
  EXPECT_FLOAT_EQ(y.data()[1], 2.0f);
}

TEST(ConvTranspose2d, IsTheAdjointOfConv2dWithTheSameWeights) {
  // <conv(x), y> == <x, deconv(y)> when both share the kernel (channel roles swapped) and have no bias.
  // A stride-2 conv maps sizes 9 and 10 both to 5; output_padding 0 and 1 select which one comes back.
  const int k = 3, s = 2, p = 1, a = 3, b = 4;
  for (int output_padding : {0, 1}) {
    const int side = 9 + output_padding;
    auto conv = single_layer({side, side, a},
                             Conv2d({.in_channels = a, .out_channels = b, .kernel = k, .stride = s, .padding = p}));
    auto deconv = single_layer({5, 5, b}, ConvTranspose2d({.in_channels = b,
                                                           .out_channels = a,
                                                           .kernel = k,
                                                           .stride = s,
                                                           .padding = p,
                                                           .output_padding = output_padding}));
    auto& c = conv->layer_as<Conv2d>(1);
    auto& d = deconv->layer_as<ConvTranspose2d>(1);
    std::fill_n(c.bias().value, b, 0.0f);
    std::fill_n(d.bias().value, a, 0.0f);
    for (int ky = 0; ky < k; ++ky)
      for (int kx = 0; kx < k; ++kx)
        for (int i = 0; i < a; ++i)
          for (int o = 0; o < b; ++o)  // deconv w[o][ky][kx][i] = conv w[ky][kx][i][o]
            d.weight().value[((o * k + ky) * k + kx) * a + i] = c.weight().value[((ky * k + kx) * a + i) * b + o];
    Tensor x = random_tensor(2, {side, side, a}, 1);
    Tensor y = random_tensor(2, {5, 5, b}, 2);
    const Tensor& cx = conv->forward(x);
    ASSERT_EQ(cx.shape(), (Shape{5, 5, b}));
    double lhs = 0.0;
    for (std::size_t i = 0; i < cx.size(); ++i) lhs += static_cast<double>(cx.data()[i]) * y.data()[i];
    const Tensor& dy = deconv->forward(y);
    ASSERT_EQ(dy.shape(), (Shape{side, side, a}));
    double rhs = 0.0;
    for (std::size_t i = 0; i < dy.size(); ++i) rhs += static_cast<double>(dy.data()[i]) * x.data()[i];
    EXPECT_NEAR(lhs, rhs, 1e-5 * std::abs(lhs) + 1e-4) << "output_padding " << output_padding;
  }
}

TEST(ConvTranspose2d, GradientsMatchFiniteDifferencesWithStrideAndOutputPadding) {
  auto graph = single_layer(
      {4, 3, 3},
      ConvTranspose2d(
          {.in_channels = 3, .out_channels = 4, .kernel = 3, .stride = 2, .padding = 1, .output_padding = 1}));
  Tensor x = random_tensor(2, {4, 3, 3}, 8);
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok()) << result.describe();
}

TEST(ConvTranspose2d, GradientsMatchFiniteDifferencesWithFusedRelu) {
  auto graph = single_layer({3, 3, 2}, ConvTranspose2d({.in_channels = 2,
                                                        .out_channels = 3,
                                                        .kernel = 4,
                                                        .stride = 2,
                                                        .padding = 1,
                                                        .activation = Activation::kRelu}));
  Tensor x = random_tensor(2, {3, 3, 2}, 9);
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok()) << result.describe();
}

}  // namespace
}  // namespace surveyor::nn
