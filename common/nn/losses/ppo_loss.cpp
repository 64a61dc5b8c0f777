#include "common/nn/losses/ppo_loss.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "common/nn/losses/categorical.hpp"

namespace surveyor::nn {

std::vector<std::pair<std::string, double>> PpoLossMetrics::named() const {
  return {{"losses/policy_loss", pg_loss},
          {"losses/value_loss", v_loss},
          {"losses/entropy", entropy},
          {"losses/old_approx_kl", old_approx_kl},
          {"losses/approx_kl", approx_kl},
          {"losses/clipfrac", clipfrac},
          {"losses/loss", loss}};
}

PpoLossMetrics ppo_loss(const Tensor& head, const PpoMinibatch& batch, const PpoLossConfig& config, Tensor& grad_head) {
  const int n = head.batch();
  const int outputs = static_cast<int>(head.sample_size());
  const int k = outputs - 1;
  const auto size = static_cast<std::size_t>(n);
  if (n < 1 || k < 1 || batch.actions.size() != size || batch.old_log_probs.size() != size ||
      batch.advantages.size() != size || batch.returns.size() != size || batch.old_values.size() != size) {
    throw std::invalid_argument(fmt::format("ppo_loss: head {} x {} does not match the minibatch sizes", n, outputs));
  }
  grad_head.resize(n, head.shape());
  grad_head.set_zero();

  // Advantage normalisation with the unbiased std, as torch.std in CleanRL.
  double mean = 0.0;
  double std_dev = 0.0;
  if (config.norm_adv) {
    for (float a : batch.advantages) mean += a;
    mean /= n;
    double var = 0.0;
    for (float a : batch.advantages) var += (a - mean) * (a - mean);
    std_dev = n > 1 ? std::sqrt(var / (n - 1)) : 0.0;
  }

  PpoLossMetrics m;
  std::vector<float> log_probs(static_cast<std::size_t>(k));
  const double c = config.clip_coef;
  const float inv_n = 1.0f / static_cast<float>(n);
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const float* row = head.sample(i);
    float* grad = grad_head.sample(i);
    const int action = batch.actions[ui];
    if (action < 0 || action >= k) throw std::invalid_argument(fmt::format("ppo_loss: action {} of {}", action, k));
    log_softmax({row, static_cast<std::size_t>(k)}, log_probs);
    const double adv = config.norm_adv ? (batch.advantages[ui] - mean) / (std_dev + 1e-8) : batch.advantages[ui];

    const double log_ratio = static_cast<double>(log_probs[static_cast<std::size_t>(action)]) - batch.old_log_probs[ui];
    const double ratio = std::exp(log_ratio);
    m.old_approx_kl += -log_ratio;
    m.approx_kl += (ratio - 1.0) - log_ratio;
    m.clipfrac += std::abs(ratio - 1.0) > c ? 1.0 : 0.0;

    const double pg_unclipped = -adv * ratio;
    const double pg_clipped = -adv * std::clamp(ratio, 1.0 - c, 1.0 + c);
    m.pg_loss += std::max(pg_unclipped, pg_clipped);
    // d pg / d log pi(a) = -A r where the unclipped term is the max (inside the clip range both agree);
    // 0 where the clipped term wins, since clip(r) is constant there.
    const double dpg_dlogp = pg_unclipped >= pg_clipped ? -adv * ratio : 0.0;
    add_log_prob_grad(log_probs, action, static_cast<float>(dpg_dlogp) * inv_n, {grad, static_cast<std::size_t>(k)});

    const float h = entropy(log_probs);
    m.entropy += h;
    // d(-ent_coef * mean H)/dz = -ent_coef / n * dH/dz
    add_entropy_grad(log_probs, -config.ent_coef * inv_n, {grad, static_cast<std::size_t>(k)});

    const double v = row[k];
    const double ret = batch.returns[ui];
    double v_term = (v - ret) * (v - ret);
    double dv = 2.0 * (v - ret);  // d(v - R)^2 / dv
    if (config.clip_vloss) {
      const double old_v = batch.old_values[ui];
      const double v_clipped = old_v + std::clamp(v - old_v, -c, c);
      const double clipped_term = (v_clipped - ret) * (v_clipped - ret);
      if (clipped_term > v_term) {
        v_term = clipped_term;
        // d(v_clipped - R)^2 / dv = 2 (v_clipped - R) inside the clip range, 0 outside
        dv = std::abs(v - old_v) < c ? 2.0 * (v_clipped - ret) : 0.0;
      }
    }
    m.v_loss += v_term;
    // d(vf_coef * 0.5 * mean(term))/dv
    grad[k] = static_cast<float>(config.vf_coef * 0.5 * dv) * inv_n;
  }
  m.pg_loss /= n;
  m.v_loss = 0.5 * m.v_loss / n;
  m.entropy /= n;
  m.old_approx_kl /= n;
  m.approx_kl /= n;
  m.clipfrac /= n;
  m.loss = m.pg_loss - config.ent_coef * m.entropy + config.vf_coef * m.v_loss;
  return m;
}

}  // namespace surveyor::nn
