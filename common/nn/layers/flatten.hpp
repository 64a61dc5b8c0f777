#pragma once
// Reshapes each sample [h][w][c] to a 1 x 1 x (h*w*c) feature vector, in memory order (h, w, c). Linear
// accepts images directly with the same ordering, so models need this layer only for clarity; it copies.
#include "common/nn/layers/layer.hpp"

namespace surveyor::nn {

class Flatten final : public Layer {
 public:
  [[nodiscard]] std::string kind() const override { return "flatten"; }
  [[nodiscard]] nlohmann::json config() const override;
  [[nodiscard]] Shape output_shape(std::span<const Shape> inputs) const override {
    return {1, 1, static_cast<int>(inputs[0].size())};
  }
  void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) override;
  void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                std::span<const GradTarget> grad_inputs, ThreadPool& pool) override;
};

}  // namespace surveyor::nn
