#pragma once
// The paper's actor-critic: the Nature-DQN CNN (Mnih et al. 2015) on the single-channel state image,
// 32 filters 8x8 stride 4, 64 4x4/2, 64 3x3/1, a 512-unit layer, and 9 outputs (8 action logits and the
// value), with PPO's orthogonal initialisation (gain sqrt(2) for hidden layers, 0.01 for the logits,
// 1 for the value, biases zero).
#include <cstdint>
#include <memory>

#include "common/nn/graph.hpp"

namespace surveyor::learner {

// Throws std::invalid_argument when the image is too small for the three convolutions (side < 36).
[[nodiscard]] std::unique_ptr<nn::Graph> make_actor_critic(int image_side, int threads, std::uint64_t seed);

}  // namespace surveyor::learner
