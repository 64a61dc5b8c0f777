#pragma once
// Adam (Kingma & Ba) with bias correction over one flat parameter buffer, plus the global-norm gradient
// clip PPO uses. State (m, v, step) is exposed for checkpoints.
#include <cstdint>
#include <span>
#include <vector>

namespace surveyor::learner {

struct AdamParams {
  float beta1 = 0.9F;
  float beta2 = 0.999F;
  float eps = 1e-5F;  // CleanRL's PPO uses 1e-5
};

class Adam {
 public:
  using Params = AdamParams;

  explicit Adam(std::size_t size, const Params& params = Params{});

  // values -= lr * m_hat / (sqrt(v_hat) + eps), after updating m, v with `grads`.
  void step(std::span<float> values, std::span<const float> grads, double lr);

  [[nodiscard]] std::int64_t steps() const { return step_; }
  [[nodiscard]] std::span<float> m() { return m_; }
  [[nodiscard]] std::span<float> v() { return v_; }
  [[nodiscard]] std::span<const float> m() const { return m_; }
  [[nodiscard]] std::span<const float> v() const { return v_; }
  void set_steps(std::int64_t steps) { step_ = steps; }

 private:
  Params params_;
  std::vector<float> m_, v_;
  std::int64_t step_ = 0;
};

// Scales `grads` so their global L2 norm is at most `max_norm`; returns the norm before clipping.
double clip_grad_norm(std::span<float> grads, double max_norm);

}  // namespace surveyor::learner
