#include "common/nn/layers/activations.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {

nlohmann::json Relu::config() const { return nlohmann::json::object(); }
nlohmann::json Sigmoid::config() const { return nlohmann::json::object(); }

float sigmoid(float x) {
  if (x >= 0.0f) return 1.0f / (1.0f + std::exp(-x));
  const float e = std::exp(x);
  return e / (1.0f + e);
}

void Relu::forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) {
  const Tensor& x = *inputs[0];
  output.resize(x.batch(), x.shape());
  parallel_blocks(pool, x.size(), kElementBlock, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) output.data()[i] = std::max(x.data()[i], 0.0f);
  });
}

void Relu::backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                    std::span<const GradTarget> grad_inputs, ThreadPool& pool) {
  if (grad_inputs.empty() || grad_inputs[0].tensor == nullptr) return;
  // dy/dx = [y > 0]
  relu_mask_inplace(pool, output.data(), grad_output.data(), output.size());
  Tensor& dx = *grad_inputs[0].tensor;
  if (!grad_inputs[0].accumulate) dx.resize(inputs[0]->batch(), inputs[0]->shape());
  copy_or_add(pool, grad_output.data(), dx.data(), output.size(), grad_inputs[0].accumulate);
}

void Sigmoid::forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) {
  const Tensor& x = *inputs[0];
  output.resize(x.batch(), x.shape());
  parallel_blocks(pool, x.size(), kElementBlock, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) output.data()[i] = sigmoid(x.data()[i]);
  });
}

void Sigmoid::backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                       std::span<const GradTarget> grad_inputs, ThreadPool& pool) {
  if (grad_inputs.empty() || grad_inputs[0].tensor == nullptr) return;
  Tensor& dx = *grad_inputs[0].tensor;
  const bool accumulate = grad_inputs[0].accumulate;
  if (!accumulate) dx.resize(inputs[0]->batch(), inputs[0]->shape());
  parallel_blocks(pool, output.size(), kElementBlock, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) {
      const float y = output.data()[i];
      // dy/dx = y (1 - y)
      const float g = grad_output.data()[i] * y * (1.0f - y);
      dx.data()[i] = accumulate ? dx.data()[i] + g : g;
    }
  });
}

}  // namespace surveyor::nn
