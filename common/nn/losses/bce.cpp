#include "common/nn/losses/bce.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "common/nn/layers/activations.hpp"

namespace surveyor::nn {

double bce_with_logits(std::span<const float> logits, std::span<const float> targets, std::span<float> grad_logits,
                       const BceOptions& options) {
  const std::size_t n = logits.size();
  if (targets.size() != n || grad_logits.size() != n || (!options.weights.empty() && options.weights.size() != n) ||
      (!options.mask.empty() && options.mask.size() != n)) {
    throw std::invalid_argument(fmt::format("bce_with_logits: {} logits but {} targets, {} grads, {} weights, {} mask",
                                            n, targets.size(), grad_logits.size(), options.weights.size(),
                                            options.mask.size()));
  }
  std::size_t selected = 0;
  for (std::size_t i = 0; i < n; ++i) selected += options.mask.empty() || options.mask[i] != 0 ? 1u : 0u;
  if (selected == 0) {
    std::fill(grad_logits.begin(), grad_logits.end(), 0.0f);
    return 0.0;
  }
  const double inv = 1.0 / static_cast<double>(selected);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!options.mask.empty() && options.mask[i] == 0) {
      grad_logits[i] = 0.0f;
      continue;
    }
    const double w = options.weights.empty() ? 1.0 : options.weights[i];
    const double x = logits[i];
    const double y = targets[i];
    sum += w * (std::max(x, 0.0) - x * y + std::log1p(std::exp(-std::abs(x))));
    // dl/dx = sigmoid(x) - y
    grad_logits[i] = static_cast<float>(w * (sigmoid(logits[i]) - y) * inv);
  }
  return sum * inv;
}

double bce_with_logits(const Tensor& logits, const Tensor& targets, Tensor& grad_logits, const BceOptions& options) {
  grad_logits.resize(logits.batch(), logits.shape());
  if (targets.size() != logits.size()) {
    throw std::invalid_argument(
        fmt::format("bce_with_logits: {} logits but {} targets", logits.size(), targets.size()));
  }
  return bce_with_logits(logits.values(), targets.values(), grad_logits.values(), options);
}

}  // namespace surveyor::nn
