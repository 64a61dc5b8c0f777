#pragma once
// The PPO objective of CleanRL's ppo.py on the network's 9 outputs per sample (8 action logits and the
// value), with its analytic gradient:
//
//   loss = pg_loss - ent_coef * entropy + vf_coef * v_loss
//   pg_loss = mean_i max(-A_i r_i, -A_i clip(r_i, 1 - c, 1 + c)),  r_i = exp(logp_i - logp_old_i)
//   v_loss  = 0.5 mean_i max((V_i - R_i)^2, (V_old_i + clip(V_i - V_old_i, -c, c) - R_i)^2)   (clip_vloss)
//           = 0.5 mean_i (V_i - R_i)^2                                                      (otherwise)
//   entropy = mean_i H(softmax(z_i))
#include <cstdint>
#include <span>

#include "common/rl/categorical.hpp"

namespace surveyor::learner {

using rl::kNetOutputs;
using rl::kNumActions;

struct PpoLossParams {
  float clip_coef = 0.1F;
  bool clip_vloss = true;
  float ent_coef = 0.01F;
  float vf_coef = 0.5F;
};

struct PpoLossMetrics {
  double loss = 0.0;
  double policy_loss = 0.0;
  double value_loss = 0.0;
  double entropy = 0.0;
  double approx_kl = 0.0;  // mean((r - 1) - log r), CleanRL's low-variance estimator
  double clipfrac = 0.0;   // fraction of samples with |r - 1| > clip_coef
};

struct PpoBatch {
  std::span<const std::uint8_t> actions;   // [B]
  std::span<const float> old_log_probs;    // [B]
  std::span<const float> advantages;       // [B] (already normalised if requested)
  std::span<const float> returns;          // [B]
  std::span<const float> old_values;       // [B]
};

// `outputs` is [B * 9]; writes dloss/doutputs into `grad` [B * 9]. Throws std::invalid_argument on size
// mismatch.
PpoLossMetrics ppo_loss(std::span<const float> outputs, const PpoBatch& batch, const PpoLossParams& params,
                        std::span<float> grad);

}  // namespace surveyor::learner
