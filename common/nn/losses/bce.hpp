#pragma once
// Binary cross-entropy on logits, the map predictor's loss: per cell
//   l_i = max(x_i, 0) - x_i * y_i + log(1 + exp(-|x_i|))      (= -y log s(x) - (1 - y) log(1 - s(x)), stable)
// averaged over the selected cells: loss = sum_i m_i w_i l_i / sum_i m_i, with optional per-cell weights
// w (default 1) and a mask m (default all cells; padding cells are masked out). As PyTorch's mean
// reduction with `weight`, weights do not change the denominator. The gradient is already averaged:
//   dloss/dx_i = m_i w_i (sigmoid(x_i) - y_i) / sum_j m_j.
#include <cstdint>
#include <span>

#include "common/nn/tensor.hpp"

namespace surveyor::nn {

struct BceOptions {
  std::span<const float> weights;      // empty, or one weight per cell
  std::span<const std::uint8_t> mask;  // empty, or one flag per cell (non-zero = counted)
};

// Writes the gradient into grad_logits (same size as logits) and returns the loss; 0 (and zero gradient)
// when no cell is selected. Throws std::invalid_argument on size mismatches.
double bce_with_logits(std::span<const float> logits, std::span<const float> targets, std::span<float> grad_logits,
                       const BceOptions& options = {});

// The same on tensors; grad_logits is resized like logits.
double bce_with_logits(const Tensor& logits, const Tensor& targets, Tensor& grad_logits,
                       const BceOptions& options = {});

}  // namespace surveyor::nn
