#include "common/nn/optim/grad_clip.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {
namespace {
constexpr std::size_t kNormBlock = 4 * kElementBlock;
}

double global_norm(std::span<const float> grads, ThreadPool* pool) {
  std::vector<double> partial(static_cast<std::size_t>(block_count(grads.size(), kNormBlock)), 0.0);
  auto sum_block = [&](std::size_t begin, std::size_t end, int) {
    double s = 0.0;
    for (std::size_t i = begin; i < end; ++i) s += static_cast<double>(grads[i]) * grads[i];
    partial[begin / kNormBlock] = s;
  };
  if (pool == nullptr) {
    for (std::size_t b = 0; b < partial.size(); ++b)
      sum_block(b * kNormBlock, std::min(grads.size(), (b + 1) * kNormBlock), 0);
  } else {
    parallel_blocks(*pool, grads.size(), kNormBlock, sum_block);
  }
  double total = 0.0;
  for (double s : partial) total += s;
  return std::sqrt(total);
}

double clip_grad_norm(std::span<float> grads, double max_norm, ThreadPool* pool) {
  const double norm = global_norm(grads, pool);
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1.0) {
    const auto scale = static_cast<float>(coef);
    for (float& g : grads) g *= scale;
  }
  return norm;
}

}  // namespace surveyor::nn
