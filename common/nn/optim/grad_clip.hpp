#pragma once
// Global-norm gradient clipping as torch.nn.utils.clip_grad_norm_ (PPO uses max_norm 0.5): all gradients
// are scaled by max_norm / (norm + 1e-6) when their joint L2 norm exceeds max_norm.
#include <span>

#include "common/nn/thread_pool.hpp"

namespace surveyor::nn {

// sqrt(sum g^2), summed in double over fixed blocks in block order: the same value for any thread count.
[[nodiscard]] double global_norm(std::span<const float> grads, ThreadPool* pool = nullptr);

// Clips in place; returns the norm before clipping.
double clip_grad_norm(std::span<float> grads, double max_norm, ThreadPool* pool = nullptr);

}  // namespace surveyor::nn
