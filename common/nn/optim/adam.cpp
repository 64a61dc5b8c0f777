#include "common/nn/optim/adam.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {
namespace {

struct Coefficients {
  float b1, b2, step_size, inv_bc2_sqrt, eps;
};

// A plain loop over restrict pointers: with -fno-math-errno (set for this library) GCC vectorises it,
// exact vsqrtps included.
void adam_update(float* __restrict p, const float* __restrict g, float* __restrict m, float* __restrict v,
                 std::size_t count, Coefficients k) {
  for (std::size_t i = 0; i < count; ++i) {
    m[i] = k.b1 * m[i] + (1.0f - k.b1) * g[i];
    v[i] = k.b2 * v[i] + (1.0f - k.b2) * g[i] * g[i];
    p[i] -= k.step_size * m[i] / (std::sqrt(v[i]) * k.inv_bc2_sqrt + k.eps);
  }
}

}  // namespace

Adam::Adam(std::size_t size, const AdamConfig& config) : config_(config), m_(size, 0.0f), v_(size, 0.0f) {}

void Adam::step(std::span<float> values, std::span<const float> grads, ThreadPool* pool) {
  if (values.size() != m_.size() || grads.size() != m_.size()) {
    throw std::invalid_argument(fmt::format("Adam::step: {} values and {} grads for an optimiser of {}", values.size(),
                                            grads.size(), m_.size()));
  }
  ++steps_;
  const double t = static_cast<double>(steps_);
  const float b1 = config_.beta1;
  const float b2 = config_.beta2;
  const float step_size = static_cast<float>(config_.lr / (1.0 - std::pow(static_cast<double>(b1), t)));
  const float inv_bc2_sqrt = static_cast<float>(1.0 / std::sqrt(1.0 - std::pow(static_cast<double>(b2), t)));
  const float eps = config_.eps;
  float* p = values.data();
  const float* g = grads.data();
  float* m = m_.data();
  float* v = v_.data();
  auto update = [=](std::size_t begin, std::size_t end) {
    adam_update(p + begin, g + begin, m + begin, v + begin, end - begin, {b1, b2, step_size, inv_bc2_sqrt, eps});
  };
  if (pool == nullptr) {
    update(0, m_.size());
    return;
  }
  parallel_blocks(*pool, m_.size(), 4 * kElementBlock,
                  [&](std::size_t begin, std::size_t end, int) { update(begin, end); });
}

}  // namespace surveyor::nn
