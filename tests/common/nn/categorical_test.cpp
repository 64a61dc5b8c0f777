#include "common/nn/losses/categorical.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/gradcheck.hpp"

namespace surveyor::nn {
namespace {

TEST(Categorical, LogSoftmaxAndEntropyMatchHandComputedValues) {
  // logits (0, ln 3): p = (1/4, 3/4); H = -(1/4 ln 1/4 + 3/4 ln 3/4)
  const std::vector<float> logits{0.0f, std::log(3.0f)};
  std::vector<float> lp(2);
  log_softmax(logits, lp);
  EXPECT_NEAR(lp[0], std::log(0.25), 1e-6);
  EXPECT_NEAR(lp[1], std::log(0.75), 1e-6);
  EXPECT_NEAR(entropy(lp), -(0.25 * std::log(0.25) + 0.75 * std::log(0.75)), 1e-6);
  // shifting every logit leaves the distribution unchanged, even far beyond exp's range
  const std::vector<float> shifted{1000.0f, 1000.0f + std::log(3.0f)};
  log_softmax(shifted, lp);
  EXPECT_NEAR(lp[0], std::log(0.25), 1e-4);
}

TEST(Categorical, SamplingInvertsTheCumulativeDistribution) {
  const std::vector<float> logits{0.0f, std::log(3.0f)};  // p = (0.25, 0.75)
  EXPECT_EQ(sample_categorical(logits, 0.0), 0);
  EXPECT_EQ(sample_categorical(logits, 0.2499), 0);
  EXPECT_EQ(sample_categorical(logits, 0.2501), 1);
  EXPECT_EQ(sample_categorical(logits, 0.9999999), 1);
  const std::vector<float> never_first{-1e30f, 0.0f, 0.0f};  // p_0 underflows to exactly 0
  EXPECT_NE(sample_categorical(never_first, 0.0), 0);
}

TEST(Categorical, SampleFrequenciesFollowTheProbabilities) {
  const std::vector<float> logits{0.5f, -1.0f, 2.0f, 0.0f, 0.0f, 1.0f, -0.5f, 0.3f};
  std::vector<float> lp(8);
  log_softmax(logits, lp);
  Rng rng(42);
  std::vector<int> counts(8, 0);
  const int draws = 200000;
  for (int i = 0; i < draws; ++i) ++counts[static_cast<std::size_t>(sample_categorical(logits, rng))];
  for (std::size_t j = 0; j < 8; ++j) {
    const double p = std::exp(lp[j]);
    EXPECT_NEAR(counts[j] / static_cast<double>(draws), p, 4.0 * std::sqrt(p * (1 - p) / draws)) << "action " << j;
  }
  EXPECT_EQ(argmax(logits), 2);
}

TEST(Categorical, LogProbAndEntropyGradientsMatchFiniteDifferences) {
  std::vector<float> logits{0.5f, -1.0f, 2.0f, 0.0f, 0.1f, 1.0f, -0.5f, 0.3f};
  std::vector<float> lp(8);
  auto objective = [&]() {  // 0.7 log p_2 - 1.3 H
    log_softmax(logits, lp);
    return 0.7 * lp[2] - 1.3 * entropy(lp);
  };
  objective();
  std::vector<float> grad(8, 0.0f);
  add_log_prob_grad(lp, 2, 0.7f, grad);
  add_entropy_grad(lp, -1.3f, grad);
  const auto result = testing::check_gradient(logits, grad, objective, "logits");
  EXPECT_TRUE(result.ok(1e-3)) << result.describe();
}

}  // namespace
}  // namespace surveyor::nn
