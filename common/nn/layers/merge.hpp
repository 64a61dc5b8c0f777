#pragma once
// The two ways a skip connection joins two branches: Add (same shapes, ResNet style) and Concat (same
// height and width, channels stacked: first input's channels, then the second's, as in U-Net).
#include "common/nn/layers/layer.hpp"

namespace surveyor::nn {

class Add final : public Layer {
 public:
  [[nodiscard]] std::string kind() const override { return "add"; }
  [[nodiscard]] nlohmann::json config() const override;
  [[nodiscard]] int arity() const override { return 2; }
  [[nodiscard]] Shape output_shape(std::span<const Shape> inputs) const override;
  void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) override;
  void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                std::span<const GradTarget> grad_inputs, ThreadPool& pool) override;
};

class Concat final : public Layer {
 public:
  [[nodiscard]] std::string kind() const override { return "concat"; }
  [[nodiscard]] nlohmann::json config() const override;
  [[nodiscard]] int arity() const override { return 2; }
  [[nodiscard]] Shape output_shape(std::span<const Shape> inputs) const override;
  void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) override;
  void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                std::span<const GradTarget> grad_inputs, ThreadPool& pool) override;
};

}  // namespace surveyor::nn
