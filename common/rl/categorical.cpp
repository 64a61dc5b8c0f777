#include "common/rl/categorical.hpp"

#include <algorithm>
#include <cmath>

namespace surveyor::rl {

void log_softmax8(const float* logits, float* out) {
  const float m = *std::max_element(logits, logits + kNumActions);
  double sum = 0.0;
  for (int j = 0; j < kNumActions; ++j) sum += std::exp(static_cast<double>(logits[j] - m));
  const auto log_z = static_cast<float>(std::log(sum)) + m;
  for (int j = 0; j < kNumActions; ++j) out[j] = logits[j] - log_z;
}

int sample_action(const float* logits, nn::Rng& rng, float* log_prob) {
  float lp[kNumActions];
  log_softmax8(logits, lp);
  // Inverse-CDF sampling on a uniform double; the last action absorbs rounding.
  const double u = rng.uniform();
  double cdf = 0.0;
  int a = kNumActions - 1;
  for (int j = 0; j < kNumActions; ++j) {
    cdf += std::exp(static_cast<double>(lp[j]));
    if (u < cdf) {
      a = j;
      break;
    }
  }
  *log_prob = lp[a];
  return a;
}

int greedy_action(const float* logits) {
  return static_cast<int>(std::max_element(logits, logits + kNumActions) - logits);
}

}  // namespace surveyor::rl
