#pragma once
// Elementwise activations as standalone layers. Conv2d, ConvTranspose2d and Linear can fuse ReLU into their
// output write instead (cheaper: no extra pass over memory); these are for graphs that need them apart.
// Both differentiate through their own output, which the Graph keeps, so they cache nothing.
#include "common/nn/layers/layer.hpp"

namespace surveyor::nn {

class Relu final : public Layer {
 public:
  [[nodiscard]] std::string kind() const override { return "relu"; }
  [[nodiscard]] nlohmann::json config() const override;
  [[nodiscard]] Shape output_shape(std::span<const Shape> inputs) const override { return inputs[0]; }
  void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) override;
  void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                std::span<const GradTarget> grad_inputs, ThreadPool& pool) override;
};

class Sigmoid final : public Layer {
 public:
  [[nodiscard]] std::string kind() const override { return "sigmoid"; }
  [[nodiscard]] nlohmann::json config() const override;
  [[nodiscard]] Shape output_shape(std::span<const Shape> inputs) const override { return inputs[0]; }
  void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) override;
  void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                std::span<const GradTarget> grad_inputs, ThreadPool& pool) override;
};

// Numerically stable logistic function: never overflows exp() for large |x|.
[[nodiscard]] float sigmoid(float x);

}  // namespace surveyor::nn
