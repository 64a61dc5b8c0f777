#include "common/nn/losses/categorical.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::nn {
namespace {

void check_sizes(const char* who, std::size_t a, std::size_t b) {
  if (a != b || a == 0) throw std::invalid_argument(fmt::format("{}: sizes {} and {} differ or are empty", who, a, b));
}

}  // namespace

void log_softmax(std::span<const float> logits, std::span<float> log_probs) {
  check_sizes("log_softmax", logits.size(), log_probs.size());
  const float max = *std::max_element(logits.begin(), logits.end());
  double sum = 0.0;
  for (float z : logits) sum += std::exp(static_cast<double>(z - max));
  const float log_sum = max + static_cast<float>(std::log(sum));
  for (std::size_t j = 0; j < logits.size(); ++j) log_probs[j] = logits[j] - log_sum;
}

float entropy(std::span<const float> log_probs) {
  double h = 0.0;
  for (float lp : log_probs) h -= std::exp(static_cast<double>(lp)) * lp;
  return static_cast<float>(h);
}

int sample_categorical(std::span<const float> logits, double u) {
  if (logits.empty()) throw std::invalid_argument("sample_categorical: no logits");
  const float max = *std::max_element(logits.begin(), logits.end());
  double total = 0.0;
  for (float z : logits) total += std::exp(static_cast<double>(z - max));
  const double target = u * total;
  double cumulative = 0.0;
  int last_possible = 0;
  for (std::size_t j = 0; j < logits.size(); ++j) {
    const double p = std::exp(static_cast<double>(logits[j] - max));
    if (p <= 0.0) continue;
    cumulative += p;
    last_possible = static_cast<int>(j);
    if (target < cumulative) return last_possible;
  }
  return last_possible;  // u within rounding of 1
}

int argmax(std::span<const float> logits) {
  if (logits.empty()) throw std::invalid_argument("argmax: no logits");
  return static_cast<int>(std::max_element(logits.begin(), logits.end()) - logits.begin());
}

void add_log_prob_grad(std::span<const float> log_probs, int action, float scale, std::span<float> grad_logits) {
  check_sizes("add_log_prob_grad", log_probs.size(), grad_logits.size());
  if (action < 0 || static_cast<std::size_t>(action) >= log_probs.size()) {
    throw std::invalid_argument(fmt::format("add_log_prob_grad: action {} of {}", action, log_probs.size()));
  }
  for (std::size_t j = 0; j < log_probs.size(); ++j) {
    // d(log p_a)/dz_j = [j == a] - p_j
    const float d = (static_cast<int>(j) == action ? 1.0f : 0.0f) - std::exp(log_probs[j]);
    grad_logits[j] += scale * d;
  }
}

void add_entropy_grad(std::span<const float> log_probs, float scale, std::span<float> grad_logits) {
  check_sizes("add_entropy_grad", log_probs.size(), grad_logits.size());
  const float h = entropy(log_probs);
  for (std::size_t j = 0; j < log_probs.size(); ++j) {
    // dH/dz_j = -p_j (log p_j + H)
    const float p = std::exp(log_probs[j]);
    grad_logits[j] += scale * (-p * (log_probs[j] + h));
  }
}

}  // namespace surveyor::nn
