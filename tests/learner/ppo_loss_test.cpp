#include "learner/ppo_loss.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/nn/rng.hpp"

namespace surveyor::learner {
namespace {

struct Case {
  std::vector<float> outputs;
  std::vector<std::uint8_t> actions;
  std::vector<float> old_log_probs, advantages, returns, old_values;
  PpoBatch batch() const { return PpoBatch{actions, old_log_probs, advantages, returns, old_values}; }
};

Case random_case(std::uint64_t seed, int n) {
  nn::Rng rng(seed);
  Case c;
  for (int i = 0; i < n * kNetOutputs; ++i) c.outputs.push_back(static_cast<float>(rng.normal()));
  for (int i = 0; i < n; ++i) {
    c.actions.push_back(static_cast<std::uint8_t>(rng.next() % 8));
    // Old log-probs near the current ones so some ratios fall inside and some outside the clip range.
    float lp[kNumActions];
    rl::log_softmax8(c.outputs.data() + i * kNetOutputs, lp);
    c.old_log_probs.push_back(lp[c.actions.back()] + static_cast<float>(0.3 * rng.normal()));
    c.advantages.push_back(static_cast<float>(rng.normal()));
    c.returns.push_back(static_cast<float>(rng.normal()));
    c.old_values.push_back(c.outputs[static_cast<std::size_t>(i * kNetOutputs + kNumActions)] + static_cast<float>(0.2 * rng.normal()));
  }
  return c;
}

TEST(PpoLoss, GradientMatchesCentralDifferences) {
  for (const bool clip_v : {true, false}) {
    Case c = random_case(11, 6);
    const PpoLossParams params{0.2F, clip_v, 0.01F, 0.5F};
    std::vector<float> grad(c.outputs.size()), scratch(c.outputs.size());
    (void)ppo_loss(c.outputs, c.batch(), params, grad);
    double worst = 0.0;
    std::size_t worst_i = 0;
    for (std::size_t i = 0; i < c.outputs.size(); ++i) {
      const float keep = c.outputs[i];
      const float h = 1e-3F;
      c.outputs[i] = keep + h;
      const double up = ppo_loss(c.outputs, c.batch(), params, scratch).loss;
      c.outputs[i] = keep - h;
      const double down = ppo_loss(c.outputs, c.batch(), params, scratch).loss;
      c.outputs[i] = keep;
      const double numeric = (up - down) / (2.0 * h);
      const double err = std::abs(numeric - grad[i]) / std::max({std::abs(numeric), std::abs(static_cast<double>(grad[i])), 1e-3});
      if (err > worst) {
        worst = err;
        worst_i = i;
      }
    }
    // float32 loss with h = 1e-3: kinks of max/clip can land inside [x - h, x + h], hence 2e-2.
    EXPECT_LT(worst, 2e-2) << "worst output index " << worst_i << " (clip_vloss " << clip_v << ")";
  }
}

TEST(PpoLoss, ValueMatchesHandComputedSample) {
  // One sample, uniform logits (p = 1/8), old log-prob equal to the new one: ratio 1.
  Case c;
  c.outputs.assign(kNetOutputs, 0.0F);
  c.outputs[kNumActions] = 2.0F;  // value
  c.actions = {3};
  c.old_log_probs = {static_cast<float>(-std::log(8.0))};
  c.advantages = {1.5F};
  c.returns = {1.0F};
  c.old_values = {2.0F};
  std::vector<float> grad(kNetOutputs);
  const PpoLossMetrics m = ppo_loss(c.outputs, c.batch(), PpoLossParams{0.2F, false, 0.1F, 0.5F}, grad);
  EXPECT_NEAR(m.policy_loss, -1.5, 1e-6);
  EXPECT_NEAR(m.value_loss, 0.5 * 1.0, 1e-6);
  EXPECT_NEAR(m.entropy, std::log(8.0), 1e-6);
  EXPECT_NEAR(m.loss, -1.5 - 0.1 * std::log(8.0) + 0.5 * 0.5, 1e-6);
  EXPECT_NEAR(m.approx_kl, 0.0, 1e-7);
  // d pg / d z_3 = -A * (1 - 1/8); uniform logits are an entropy maximum, so no entropy gradient.
  EXPECT_NEAR(grad[3], -1.5 * (1.0 - 0.125), 1e-6);
  EXPECT_NEAR(grad[kNumActions], 0.5 * (2.0 - 1.0), 1e-6);
}

TEST(PpoLoss, RejectsInconsistentSizes) {
  Case c = random_case(3, 2);
  std::vector<float> grad(3);
  EXPECT_THROW((void)ppo_loss(c.outputs, c.batch(), PpoLossParams{}, grad), std::invalid_argument);
}

}  // namespace
}  // namespace surveyor::learner
