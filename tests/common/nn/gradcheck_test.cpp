// The gradient checker itself: it must pass a correct gradient and fail (naming the entry) a wrong one.
#include "tests/support/gradcheck.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace surveyor::testing {
namespace {

TEST(GradCheck, AcceptsACorrectGradientAndNamesTheWorstEntryOfAWrongOne) {
  std::vector<float> x{0.3f, -0.7f, 1.1f, 0.5f};
  auto loss = [&]() {  // L = sum x^3
    double sum = 0.0;
    for (float v : x) sum += static_cast<double>(v) * v * v;
    return sum;
  };
  std::vector<float> good, bad;
  for (float v : x) {
    good.push_back(3.0f * v * v);  // dL/dx = 3 x^2
    bad.push_back(3.0f * v * v);
  }
  bad[2] *= 1.1f;  // 10% off at entry 2
  EXPECT_TRUE(check_gradient(x, good, loss, "x").ok());
  const auto result = check_gradient(x, bad, loss, "x");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.worst_entry, "x[2]");
  EXPECT_NEAR(result.worst_error, 0.1 / 1.1, 1e-3);
}

TEST(GradCheck, JudgesAnEntryWithKinksOnBothSidesAtTheFinerScale) {
  // L(x) = x - 0.1 relu(x - d) + 0.1 relu(-x - d), d = 0.2 eps: slope 1 at 0, 0.9 beyond |x| > d. Over eps
  // both one-sided quotients read 0.92, so they agree with each other and a check at eps alone would
  // blame the correct gradient; over eps / 10 they read 1.
  constexpr double kEps = 1e-3;
  std::vector<float> x{0.0f};
  auto relu = [](double v) { return v > 0.0 ? v : 0.0; };
  auto loss = [&]() {
    const double v = x[0];
    return v - 0.1 * relu(v - 0.2 * kEps) + 0.1 * relu(-v - 0.2 * kEps);
  };
  GradCheckOptions options;
  options.eps = kEps;
  const auto result = check_gradient(x, std::vector<float>{1.0f}, loss, "x", options);
  EXPECT_TRUE(result.ok()) << result.describe();
  EXPECT_EQ(result.nonsmooth, 0u);
  EXPECT_NEAR(result.numeric, 1.0, 1e-3);
  // The slope beyond the kinks is not the gradient: 0.9 is still reported as wrong.
  const auto wrong = check_gradient(x, std::vector<float>{0.9f}, loss, "x", options);
  EXPECT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.worst_entry, "x[0]");
}

TEST(GradCheck, CountsAKinkAtTheEntryItselfAsNonsmooth) {
  // relu at exactly 0: the slopes are 0 and 1 at every scale, so no quotient says which one is right.
  std::vector<float> x{0.0f, 0.5f};
  auto loss = [&]() { return std::max(static_cast<double>(x[0]), 0.0) + 2.0 * static_cast<double>(x[1]); };
  const auto result = check_gradient(x, std::vector<float>{0.0f, 2.0f}, loss, "x");
  EXPECT_EQ(result.nonsmooth, 1u);
  EXPECT_EQ(result.checked, 2u);
  EXPECT_EQ(result.worst_entry, "x[1]");
  EXPECT_LT(result.worst_error, 1e-3);
  EXPECT_FALSE(result.ok());  // half the entries near a kink is more than a check may skip
}

}  // namespace
}  // namespace surveyor::testing
