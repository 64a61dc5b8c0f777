#include "learner/adam.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::learner {

Adam::Adam(std::size_t size, const Params& params) : params_(params), m_(size, 0.0F), v_(size, 0.0F) {}

void Adam::step(std::span<float> values, std::span<const float> grads, double lr) {
  if (values.size() != m_.size() || grads.size() != m_.size()) {
    throw std::invalid_argument(fmt::format("Adam::step: {} values / {} grads for {} parameters", values.size(), grads.size(), m_.size()));
  }
  ++step_;
  const double c1 = 1.0 - std::pow(static_cast<double>(params_.beta1), static_cast<double>(step_));
  const double c2 = 1.0 - std::pow(static_cast<double>(params_.beta2), static_cast<double>(step_));
  // Folding the bias corrections into the step size: lr_t = lr * sqrt(c2) / c1, eps_t = eps * sqrt(c2),
  // which is PyTorch's formulation exactly.
  const auto step_size = static_cast<float>(lr / c1);
  const auto sqrt_c2 = static_cast<float>(std::sqrt(c2));
  const float b1 = params_.beta1, b2 = params_.beta2, eps = params_.eps;
  for (std::size_t i = 0; i < m_.size(); ++i) {
    const float g = grads[i];
    m_[i] = b1 * m_[i] + (1.0F - b1) * g;
    v_[i] = b2 * v_[i] + (1.0F - b2) * g * g;
    values[i] -= step_size * m_[i] / (std::sqrt(v_[i]) / sqrt_c2 + eps);
  }
}

double clip_grad_norm(std::span<float> grads, double max_norm) {
  double sq = 0.0;
  for (const float g : grads) sq += static_cast<double>(g) * g;
  const double norm = std::sqrt(sq);
  if (norm > max_norm && norm > 0.0) {
    const auto scale = static_cast<float>(max_norm / (norm + 1e-6));
    for (float& g : grads) g *= scale;
  }
  return norm;
}

}  // namespace surveyor::learner
