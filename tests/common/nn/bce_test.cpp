#include "common/nn/losses/bce.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/gradcheck.hpp"

namespace surveyor::nn {
namespace {

double naive_bce(double x, double y) {
  const double s = 1.0 / (1.0 + std::exp(-x));
  return -(y * std::log(s) + (1 - y) * std::log(1 - s));
}

TEST(Bce, MatchesTheTextbookFormulaAndStaysFiniteForLargeLogits) {
  const std::vector<float> x{0.0f, 2.0f, -3.0f, 0.5f};
  const std::vector<float> y{1.0f, 0.0f, 0.0f, 1.0f};
  std::vector<float> grad(4);
  const double loss = bce_with_logits(x, y, grad);
  double expected = 0.0;
  for (std::size_t i = 0; i < 4; ++i) expected += naive_bce(x[i], y[i]) / 4;
  EXPECT_NEAR(loss, expected, 1e-6);
  EXPECT_NEAR(grad[0], (0.5 - 1.0) / 4, 1e-7);  // (sigmoid(x) - y) / n

  const std::vector<float> huge{100.0f, -100.0f};
  const std::vector<float> targets{0.0f, 1.0f};
  std::vector<float> g(2);
  EXPECT_NEAR(bce_with_logits(huge, targets, g), 100.0, 1e-4);  // naive formula gives inf
}

TEST(Bce, MaskSelectsCellsAndWeightsScaleThemWithoutChangingTheDenominator) {
  const std::vector<float> x{0.3f, -1.0f, 2.0f};
  const std::vector<float> y{1.0f, 0.0f, 1.0f};
  const std::vector<float> w{2.0f, 1.0f, 5.0f};
  const std::vector<std::uint8_t> mask{1, 1, 0};
  std::vector<float> grad(3);
  const double loss = bce_with_logits(x, y, grad, {w, mask});
  EXPECT_NEAR(loss, (2.0 * naive_bce(0.3, 1) + naive_bce(-1.0, 0)) / 2.0, 1e-6);
  EXPECT_EQ(grad[2], 0.0f);  // masked out
  const std::vector<std::uint8_t> none{0, 0, 0};
  EXPECT_EQ(bce_with_logits(x, y, grad, {{}, none}), 0.0);
}

TEST(Bce, GradientMatchesFiniteDifferences) {
  Rng rng(5);
  std::vector<float> x(40), y(40), w(40), grad(40), scratch(40);
  std::vector<std::uint8_t> mask(40);
  for (std::size_t i = 0; i < 40; ++i) {
    x[i] = static_cast<float>(rng.normal() * 2.0);
    y[i] = static_cast<float>(rng.uniform());  // soft targets work too
    w[i] = static_cast<float>(0.5 + rng.uniform());
    mask[i] = rng.uniform() < 0.8 ? 1 : 0;
  }
  bce_with_logits(x, y, grad, {w, mask});
  auto loss = [&]() { return bce_with_logits(x, y, scratch, {w, mask}); };
  const auto result = testing::check_gradient(x, grad, loss, "logits");
  EXPECT_TRUE(result.ok(1e-3)) << result.describe();
}

}  // namespace
}  // namespace surveyor::nn
