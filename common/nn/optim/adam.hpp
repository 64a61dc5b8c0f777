#pragma once
// Adam (Kingma & Ba 2015) with bias correction, over one flat parameter buffer (ParameterStore::values()
// and grads()). The update is PyTorch's, so CleanRL's hyperparameters carry over unchanged:
//   m = b1 m + (1 - b1) g;  v = b2 v + (1 - b2) g^2;  t += 1
//   p -= (lr / (1 - b1^t)) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// Elementwise, so splitting it over threads changes no bit of the result.
#include <cstdint>
#include <span>

#include "common/nn/parameters.hpp"
#include "common/nn/tensor.hpp"
#include "common/nn/thread_pool.hpp"

namespace surveyor::nn {

struct AdamConfig {
  float lr = 2.5e-4f;  // CleanRL's Atari PPO learning rate
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-5f;  // CleanRL's PPO uses 1e-5 (PyTorch's default is 1e-8)
};

class Adam {
 public:
  explicit Adam(std::size_t size, const AdamConfig& config = {});
  explicit Adam(const ParameterStore& parameters, const AdamConfig& config = {})
      : Adam(parameters.flat_size(), config) {}

  // One update of `values` from `grads` (both size()). With a pool, the elements are split over its threads.
  void step(std::span<float> values, std::span<const float> grads, ThreadPool* pool = nullptr);
  void step(ParameterStore& parameters, ThreadPool* pool = nullptr) {
    step(parameters.values(), parameters.grads(), pool);
  }

  void set_lr(float lr) { config_.lr = lr; }
  [[nodiscard]] float lr() const { return config_.lr; }
  [[nodiscard]] const AdamConfig& config() const { return config_; }
  [[nodiscard]] std::size_t size() const { return m_.size(); }

  // State, for checkpoints: the moment estimates (same layout as the parameters) and the step count t.
  [[nodiscard]] std::int64_t steps() const { return steps_; }
  void set_steps(std::int64_t steps) { steps_ = steps; }
  [[nodiscard]] std::span<float> m() { return {m_.data(), m_.size()}; }
  [[nodiscard]] std::span<float> v() { return {v_.data(), v_.size()}; }
  [[nodiscard]] std::span<const float> m() const { return {m_.data(), m_.size()}; }
  [[nodiscard]] std::span<const float> v() const { return {v_.data(), v_.size()}; }

 private:
  AdamConfig config_;
  AlignedFloats m_;
  AlignedFloats v_;
  std::int64_t steps_ = 0;
};

}  // namespace surveyor::nn
