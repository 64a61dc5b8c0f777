#pragma once
// A categorical distribution over k actions given by unnormalised logits: log-softmax, sampling,
// log-probability, entropy, and their gradients with respect to the logits (hand-differentiated).
#include <span>

#include "common/nn/rng.hpp"

namespace surveyor::nn {

// log p_j = z_j - log sum_i exp(z_i), computed after subtracting max z so exp never overflows.
void log_softmax(std::span<const float> logits, std::span<float> log_probs);

// H = -sum_j p_j log p_j, from log-probabilities.
[[nodiscard]] float entropy(std::span<const float> log_probs);

// The action whose cumulative probability first exceeds u in [0, 1) (inverse CDF: one uniform per draw,
// so a seeded stream gives the same actions everywhere). Zero-probability actions are never returned.
[[nodiscard]] int sample_categorical(std::span<const float> logits, double u);
[[nodiscard]] inline int sample_categorical(std::span<const float> logits, Rng& rng) {
  return sample_categorical(logits, rng.uniform());
}

// The most probable action; the lowest index among ties.
[[nodiscard]] int argmax(std::span<const float> logits);

// grad += scale * d(log p_action)/dz, where d(log p_a)/dz_j = [j == a] - p_j.
void add_log_prob_grad(std::span<const float> log_probs, int action, float scale, std::span<float> grad_logits);

// grad += scale * dH/dz, where dH/dz_j = -p_j (log p_j + H).
void add_entropy_grad(std::span<const float> log_probs, float scale, std::span<float> grad_logits);

}  // namespace surveyor::nn
