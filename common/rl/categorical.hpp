#pragma once
// The policy's action distribution: a categorical over the 8 moves from the network's first 8 outputs.
#include "common/nn/rng.hpp"

namespace surveyor::rl {

inline constexpr int kNumActions = 8;
inline constexpr int kNetOutputs = kNumActions + 1;  // the network emits 8 logits, then the value

// log-softmax of 8 logits into `out`.
void log_softmax8(const float* logits, float* out);
// Samples an action from softmax(logits) with `rng` (inverse CDF on one uniform draw, so one draw per
// action and the stream stays aligned across runs); returns it and writes its log-probability.
int sample_action(const float* logits, nn::Rng& rng, float* log_prob);
// The most probable action (lowest index on ties), for greedy evaluation.
int greedy_action(const float* logits);

}  // namespace surveyor::rl
