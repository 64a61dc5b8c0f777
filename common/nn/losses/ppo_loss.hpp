#pragma once
// The PPO loss in CleanRL's form, hand-differentiated with respect to the actor-critic's head output
// [batch][k + 1] (k action logits, then the value):
//
//   loss = pg_loss - ent_coef * entropy + vf_coef * v_loss
//   pg_loss = mean(max(-A * r, -A * clip(r, 1 - c, 1 + c))),  r = exp(log pi(a|s) - old log pi(a|s))
//   v_loss  = 0.5 * mean(max((v - R)^2, (old_v + clip(v - old_v, -c, c) - R)^2))   (clip_vloss)
//           = 0.5 * mean((v - R)^2)                                                   (otherwise)
//
// with A the minibatch advantages (normalised to zero mean, unit std when norm_adv). The loss owns the
// averaging over the minibatch: the gradient it writes is already divided by the batch size.
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "common/nn/tensor.hpp"

namespace surveyor::nn {

struct PpoLossConfig {
  float clip_coef = 0.2f;  // c: the surrogate's (and the value clip's) range
  bool clip_vloss = true;  // clip the value change around the old value, as CleanRL by default
  float ent_coef = 0.01f;  // entropy bonus weight
  float vf_coef = 0.5f;    // value loss weight
  bool norm_adv = true;    // normalise advantages per minibatch
};

// One minibatch; every span has `batch` entries.
struct PpoMinibatch {
  std::span<const int> actions;
  std::span<const float> old_log_probs;
  std::span<const float> advantages;
  std::span<const float> returns;
  std::span<const float> old_values;
};

struct PpoLossMetrics {
  double loss = 0.0;
  double pg_loss = 0.0;
  double v_loss = 0.0;
  double entropy = 0.0;
  double old_approx_kl = 0.0;  // mean(-log r)
  double approx_kl = 0.0;      // mean((r - 1) - log r), the low-variance estimator
  double clipfrac = 0.0;       // fraction of samples with |r - 1| > c

  // CleanRL's metric names: losses/policy_loss, losses/value_loss, losses/entropy, losses/old_approx_kl,
  // losses/approx_kl, losses/clipfrac, losses/loss.
  [[nodiscard]] std::vector<std::pair<std::string, double>> named() const;
};

// Computes the loss of `head` on `batch` and writes dL/d(head) into `grad_head` (resized like head).
// Throws std::invalid_argument when sizes disagree or an action is out of range.
PpoLossMetrics ppo_loss(const Tensor& head, const PpoMinibatch& batch, const PpoLossConfig& config, Tensor& grad_head);

}  // namespace surveyor::nn
