#pragma once
// Weight initialisation as PPO practice uses it (CleanRL's layer_init): orthogonal weights with a gain
// (sqrt(2) for ReLU hidden layers, 0.01 for the policy logits, 1 for the value) and zero biases; and
// Kaiming (He) normal initialisation for ReLU stacks trained by supervised learning.
//
// Orthogonality is that of PyTorch's torch.nn.init.orthogonal_: the weight viewed as a
// [fan_out][fan_in] matrix (rows = output units) has orthonormal rows (or columns, if it has more rows
// than columns). All draws come from the seeded Rng, so the same seed gives the same weights everywhere.
#include <span>

#include "common/nn/layers/conv2d.hpp"
#include "common/nn/layers/conv_transpose2d.hpp"
#include "common/nn/layers/linear.hpp"
#include "common/nn/rng.hpp"

namespace surveyor::nn {

// Fills `w` with gain * a (semi-)orthogonal rows x cols matrix. `w` holds it row-major, or transposed
// ([cols][rows] row-major) when `transposed_storage`.
void orthogonal(std::span<float> w, int rows, int cols, bool transposed_storage, double gain, Rng& rng);

// Orthogonal weight (rows = output units), zero bias.
void orthogonal_init(Conv2d& layer, double gain, Rng& rng);
void orthogonal_init(Linear& layer, double gain, Rng& rng);
void orthogonal_init(ConvTranspose2d& layer, double gain, Rng& rng);

// Normal weights with std = gain / sqrt(fan_in), zero bias. fan_in is the number of inputs each output
// sums: kernel^2 * in_channels for Conv2d, in_features for Linear, and kernel^2 * in_channels / stride^2
// (the average over output pixels) for ConvTranspose2d.
void kaiming_normal_init(Conv2d& layer, Rng& rng, double gain = 1.4142135623730951);
void kaiming_normal_init(Linear& layer, Rng& rng, double gain = 1.4142135623730951);
void kaiming_normal_init(ConvTranspose2d& layer, Rng& rng, double gain = 1.4142135623730951);

}  // namespace surveyor::nn
