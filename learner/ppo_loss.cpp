#include "learner/ppo_loss.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::learner {

PpoLossMetrics ppo_loss(std::span<const float> outputs, const PpoBatch& b, const PpoLossParams& p,
                        std::span<float> grad) {
  const std::size_t n = b.actions.size();
  if (n == 0 || outputs.size() != n * kNetOutputs || grad.size() != outputs.size() || b.old_log_probs.size() != n ||
      b.advantages.size() != n || b.returns.size() != n || b.old_values.size() != n) {
    throw std::invalid_argument(fmt::format("ppo_loss: inconsistent batch sizes (batch {}, outputs {})", n, outputs.size()));
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  PpoLossMetrics m;
  for (std::size_t i = 0; i < n; ++i) {
    const float* z = outputs.data() + i * kNetOutputs;
    float* g = grad.data() + i * kNetOutputs;
    float lp[kNumActions];
    rl::log_softmax8(z, lp);
    const int a = b.actions[i];
    const double ratio = std::exp(static_cast<double>(lp[a] - b.old_log_probs[i]));
    const double adv = b.advantages[i];
    const double pg1 = -adv * ratio;
    const double pg2 = -adv * std::clamp(ratio, 1.0 - p.clip_coef, 1.0 + p.clip_coef);
    m.policy_loss += std::max(pg1, pg2);
    m.approx_kl += (ratio - 1.0) - std::log(ratio);
    m.clipfrac += std::abs(ratio - 1.0) > p.clip_coef ? 1.0 : 0.0;
    // d max(pg1, pg2) / d logp: the unclipped branch is active when pg1 >= pg2 (inside the clip range
    // both are equal); there d pg1 / d logp = -A r. The clipped branch is constant in logp.
    const double dlogp = (pg1 >= pg2 ? -adv * ratio : 0.0) * inv_n;
    double entropy = 0.0;
    for (int j = 0; j < kNumActions; ++j) entropy -= std::exp(static_cast<double>(lp[j])) * lp[j];
    m.entropy += entropy;
    for (int j = 0; j < kNumActions; ++j) {
      const double pj = std::exp(static_cast<double>(lp[j]));
      // d logp_a / d z_j = [j == a] - p_j;   d H / d z_j = -p_j (log p_j + H)
      const double d_logp = (j == a ? 1.0 : 0.0) - pj;
      const double d_entropy = -pj * (lp[j] + entropy);
      g[j] = static_cast<float>(dlogp * d_logp - p.ent_coef * inv_n * d_entropy);
    }
    const double v = z[kNumActions];
    const double ret = b.returns[i];
    const double unclipped = (v - ret) * (v - ret);
    double dv = (v - ret);
    if (p.clip_vloss) {
      const double delta = v - b.old_values[i];
      const double v_clipped = b.old_values[i] + std::clamp(delta, -static_cast<double>(p.clip_coef), static_cast<double>(p.clip_coef));
      const double clipped = (v_clipped - ret) * (v_clipped - ret);
      if (clipped > unclipped) {
        // d v_clipped / d v is 1 inside the clip range and 0 outside.
        dv = std::abs(delta) < p.clip_coef ? (v_clipped - ret) : 0.0;
        m.value_loss += 0.5 * clipped;
      } else {
        m.value_loss += 0.5 * unclipped;
      }
    } else {
      m.value_loss += 0.5 * unclipped;
    }
    // d (vf_coef * 0.5 * mean (v - R)^2) / d v = vf_coef * (v - R) / n
    g[kNumActions] = static_cast<float>(p.vf_coef * dv * inv_n);
  }
  m.policy_loss *= inv_n;
  m.value_loss *= inv_n;
  m.entropy *= inv_n;
  m.approx_kl *= inv_n;
  m.clipfrac *= inv_n;
  m.loss = m.policy_loss - p.ent_coef * m.entropy + p.vf_coef * m.value_loss;
  return m;
}

}  // namespace surveyor::learner
