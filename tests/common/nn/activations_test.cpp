#include "common/nn/layers/activations.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/nn/layers/flatten.hpp"
#include "tests/common/nn/layer_testing.hpp"

namespace surveyor::nn {
namespace {

TEST(Relu, ForwardZeroesNegatives) {
  auto graph = single_layer({1, 1, 4}, Relu{});
  Tensor x(1, {1, 1, 4});
  const float xs[4] = {-2.0f, -0.0f, 0.5f, 3.0f};
  std::copy_n(xs, 4, x.data());
  const Tensor& y = graph->forward(x);
  EXPECT_EQ(y.data()[0], 0.0f);
  EXPECT_EQ(y.data()[1], 0.0f);
  EXPECT_EQ(y.data()[2], 0.5f);
  EXPECT_EQ(y.data()[3], 3.0f);
}

TEST(Relu, GradientsMatchFiniteDifferencesAwayFromTheKink) {
  auto graph = single_layer({3, 3, 2}, Relu{});
  Tensor x = random_tensor(2, {3, 3, 2}, 1);
  for (float& v : x.values()) v += v >= 0.0f ? 0.1f : -0.1f;  // keep every input >= 0.1 from 0
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok(1e-3)) << result.describe();
}

TEST(Sigmoid, ForwardIsTheLogisticFunctionAndStableForLargeInputs) {
  EXPECT_FLOAT_EQ(sigmoid(0.0f), 0.5f);
  EXPECT_NEAR(sigmoid(2.0f), 1.0 / (1.0 + std::exp(-2.0)), 1e-7);
  EXPECT_NEAR(sigmoid(-3.0f), 1.0 / (1.0 + std::exp(3.0)), 1e-7);
  EXPECT_EQ(sigmoid(-1000.0f), 0.0f);  // no overflow, no NaN
  EXPECT_EQ(sigmoid(1000.0f), 1.0f);
}

TEST(Sigmoid, GradientsMatchFiniteDifferences) {
  auto graph = single_layer({2, 3, 2}, Sigmoid{});
  Tensor x = random_tensor(3, {2, 3, 2}, 2, -4.0f, 4.0f);
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok(1e-3)) << result.describe();
}

TEST(Flatten, KeepsMemoryOrderAndPassesGradientsThrough) {
  auto graph = single_layer({2, 2, 3}, Flatten{});
  Tensor x = random_tensor(2, {2, 2, 3}, 3);
  const Tensor& y = graph->forward(x);
  ASSERT_EQ(y.shape(), (Shape{1, 1, 12}));
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(y.data()[i], x.data()[i]);
  const auto result = testing::check_graph(*graph, x);
  EXPECT_TRUE(result.ok(1e-3)) << result.describe();
}

}  // namespace
}  // namespace surveyor::nn
