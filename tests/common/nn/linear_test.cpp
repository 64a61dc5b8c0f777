#include "common/nn/layers/linear.hpp"

#include <gtest/gtest.h>

#include "tests/common/nn/layer_testing.hpp"

namespace surveyor::nn {
namespace {

TEST(Linear, ForwardMatchesHandComputedProduct) {
  // y = x W + b with W = [[1, 2], [3, 4], [5, 6]] (in = 3, out = 2), b = [0.5, -1]
  auto graph = single_layer({1, 1, 3}, Linear({.in_features = 3, .out_features = 2}));
  auto& fc = graph->layer_as<Linear>(1);
  const float w[6] = {1, 2, 3, 4, 5, 6};
  std::copy_n(w, 6, fc.weight().value);
  fc.bias().value[0] = 0.5f;
  fc.bias().value[1] = -1.0f;
  Tensor x(2, {1, 1, 3});
  const float xs[6] = {1, 0, 0, 1, 1, 1};
  std::copy_n(xs, 6, x.data());
  const Tensor& y = graph->forward(x);
  EXPECT_FLOAT_EQ(y.data()[0], 1.5f);  // row 0 of W + b
  EXPECT_FLOAT_EQ(y.data()[1], 1.0f);
  EXPECT_FLOAT_EQ(y.data()[2], 1 + 3 + 5 + 0.5f);  // sum of W's rows + b
  EXPECT_FLOAT_EQ(y.data()[3], 2 + 4 + 6 - 1.0f);
}

TEST(Linear, GradientsMatchFiniteDifferences) {
  auto graph = single_layer({1, 1, 37}, Linear({.in_features = 37, .out_features = 150}));
  Tensor x = random_tensor(5, {1, 1, 37}, 3);
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok()) << result.describe();
}

TEST(Linear, FlattensImagesAndDifferentiatesFusedRelu) {
  auto graph = single_layer({3, 2, 4}, Linear({.in_features = 24, .out_features = 9, .activation = Activation::kRelu}));
  Tensor x = random_tensor(3, {3, 2, 4}, 4);
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok()) << result.describe();
}

}  // namespace
}  // namespace surveyor::nn
