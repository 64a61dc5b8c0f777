#include "common/nn/losses/ppo_loss.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/nn/graph.hpp"
#include "common/nn/layers/linear.hpp"
#include "common/nn/losses/categorical.hpp"
#include "common/nn/optim/adam.hpp"
#include "tests/support/gradcheck.hpp"

namespace surveyor::nn {
namespace {

// A head [batch][3]: 2 logits + value.
Tensor head_of(const std::vector<float>& values, int batch) {
  Tensor t(batch, {1, 1, static_cast<int>(values.size()) / batch});
  std::copy(values.begin(), values.end(), t.data());
  return t;
}

TEST(PpoLoss, ValueMatchesHandComputedTerms) {
  // Two samples, logits (0, 0) so pi(a) = 1/2 and entropy ln 2 each.
  // Sample 0: old log pi = ln 0.25 -> ratio 2, clipped to 1.2; A = +1: max(-2, -1.2) = -1.2, clipfrac 1.
  // Sample 1: old log pi = ln 0.5 -> ratio 1; A = -1: max(1, 1) = 1.
  const Tensor head = head_of({0, 0, 1.5f, 0, 0, -0.25f}, 2);
  const std::vector<int> actions{0, 1};
  const std::vector<float> old_lp{std::log(0.25f), std::log(0.5f)};
  const std::vector<float> adv{1.0f, -1.0f};
  const std::vector<float> returns{1.0f, 0.0f};
  const std::vector<float> old_values{1.0f, 0.0f};
  PpoLossConfig config;
  config.norm_adv = false;
  config.clip_vloss = true;
  Tensor grad;
  const auto m = ppo_loss(head, {actions, old_lp, adv, returns, old_values}, config, grad);
  EXPECT_NEAR(m.pg_loss, (-1.2 + 1.0) / 2, 1e-6);
  EXPECT_NEAR(m.entropy, std::log(2.0), 1e-6);
  EXPECT_NEAR(m.clipfrac, 0.5, 1e-9);
  // values: sample 0 v = 1.5, old 1, R 1: unclipped 0.25, clipped (1.2 - 1)^2 = 0.04 -> 0.25
  //         sample 1 v = -0.25, old 0, R 0: unclipped 0.0625, clipped (-0.2)^2 = 0.04 -> 0.0625
  EXPECT_NEAR(m.v_loss, 0.5 * (0.25 + 0.0625) / 2, 1e-6);
  EXPECT_NEAR(m.loss, m.pg_loss - 0.01 * m.entropy + 0.5 * m.v_loss, 1e-9);
  // log ratios ln 2 and 0: old_approx_kl = mean(-log r), approx_kl = mean(r - 1 - log r)
  EXPECT_NEAR(m.old_approx_kl, -std::log(2.0) / 2, 1e-6);
  EXPECT_NEAR(m.approx_kl, (1.0 - std::log(2.0)) / 2, 1e-6);
  // Sample 0's surrogate is clipped, so its policy gradient is 0 (only the entropy term acts on logits);
  // its value gradient is vf_coef * 0.5 * 2 (v - R) / n = 0.5 * 0.5 * 2 * 0.5 / 2.
  EXPECT_NEAR(grad.data()[2], 0.125f, 1e-6);
  EXPECT_NEAR(grad.data()[0], 0.0f, 1e-7);  // entropy gradient is 0 at a uniform distribution
}

TEST(PpoLoss, GradientMatchesFiniteDifferencesWithAndWithoutClipping) {
  Rng rng(3);
  const int n = 16;
  const int k = 8;
  Tensor head(n, {1, 1, k + 1});
  testing::fill_uniform(head, rng, -1.0f, 1.0f);
  std::vector<int> actions(n);
  std::vector<float> old_lp(n), adv(n), returns(n), old_values(n), lp(k);
  for (int i = 0; i < n; ++i) {
    const auto u = static_cast<std::size_t>(i);
    actions[u] = static_cast<int>(rng.next() % k);
    log_softmax({head.sample(i), static_cast<std::size_t>(k)}, lp);
    // old policy near the current one, so some ratios fall inside and some outside the clip range
    old_lp[u] = lp[static_cast<std::size_t>(actions[u])] + static_cast<float>(rng.uniform() * 0.6 - 0.3);
    adv[u] = static_cast<float>(rng.normal());
    returns[u] = static_cast<float>(rng.normal());
    old_values[u] = head.sample(i)[k] + static_cast<float>(rng.uniform() * 0.6 - 0.3);
  }
  for (bool clip_vloss : {false, true}) {
    for (bool norm_adv : {false, true}) {
      PpoLossConfig config;
      config.clip_vloss = clip_vloss;
      config.norm_adv = norm_adv;
      const PpoMinibatch batch{actions, old_lp, adv, returns, old_values};
      Tensor grad;
      ppo_loss(head, batch, config, grad);
      Tensor scratch;
      auto loss = [&]() { return ppo_loss(head, batch, config, scratch).loss; };
      const auto result = testing::check_gradient(head.values(), grad.values(), loss, "head");
      EXPECT_TRUE(result.ok()) << "clip_vloss " << clip_vloss << " norm_adv " << norm_adv << ": " << result.describe();
    }
  }
}

TEST(PpoLoss, LearnsATwoArmedBanditAndRaisesTheRewardedActionsProbability) {
  // A linear policy on a constant input; arm 5 pays 1, all others 0. A few PPO updates on sampled
  // batches must move pi(5) from 1/8 to well above 1/2.
  Graph net({1, 1, 4});
  net.add("fc", Linear({.in_features = 4, .out_features = 9}), {Graph::kInput});
  net.finalize();
  Tensor obs(64, {1, 1, 4});
  for (float& v : obs.values()) v = 1.0f;
  Adam adam(net.parameters(), {.lr = 0.05f});
  Rng rng(9);
  PpoLossConfig config;
  std::vector<float> lp(8);
  auto prob_of_5 = [&]() {
    const Tensor& head = net.forward(obs);
    log_softmax({head.sample(0), 8}, lp);
    return std::exp(static_cast<double>(lp[5]));
  };
  const double before = prob_of_5();
  for (int update = 0; update < 10; ++update) {
    const Tensor& head = net.forward(obs);
    std::vector<int> actions(64);
    std::vector<float> old_lp(64), adv(64), returns(64), old_values(64);
    for (int i = 0; i < 64; ++i) {
      const auto u = static_cast<std::size_t>(i);
      log_softmax({head.sample(i), 8}, lp);
      actions[u] = sample_categorical({head.sample(i), 8}, rng);
      old_lp[u] = lp[static_cast<std::size_t>(actions[u])];
      returns[u] = actions[u] == 5 ? 1.0f : 0.0f;
      old_values[u] = head.sample(i)[8];
      adv[u] = returns[u] - old_values[u];
    }
    for (int epoch = 0; epoch < 4; ++epoch) {
      net.forward(obs);
      Tensor grad;
      ppo_loss(net.output(net.output_node()), {actions, old_lp, adv, returns, old_values}, config, grad);
      net.parameters().zero_grads();
      net.backward(grad);
      adam.step(net.parameters());
    }
  }
  const double after = prob_of_5();
  EXPECT_NEAR(before, 0.125, 0.05);
  EXPECT_GT(after, 0.5) << "pi(rewarded arm) went from " << before << " to " << after;
}

}  // namespace
}  // namespace surveyor::nn
