// The gradient checker itself: it must pass a correct gradient and fail (naming the entry) a wrong one.
#include "tests/support/gradcheck.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace surveyor::testing
