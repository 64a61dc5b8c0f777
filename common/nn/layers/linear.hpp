#pragma once
// Fully connected layer y = x W + b over each sample's flattened features (any input shape whose
// sample_size() is in_features; NHWC images flatten in (h, w, c) order), optional fused ReLU.
//
// Weight layout [in_features][out_features], so that the forward product streams W's rows as they lie.
// PyTorch's nn.Linear weight is its transpose.
#include <vector>

#include "common/nn/layers/layer.hpp"

namespace surveyor::nn {

struct LinearOptions {
  int in_features = 1;
  int out_features = 1;
  Activation activation = Activation::kNone;
};

class Linear final : public Layer {
 public:
  explicit Linear(const LinearOptions& options);

  [[nodiscard]] std::string kind() const override { return "linear"; }
  [[nodiscard]] nlohmann::json config() const override;
  [[nodiscard]] Shape output_shape(std::span<const Shape> inputs) const override;
  [[nodiscard]] std::vector<ParameterSpec> parameter_specs() const override;
  void bind_parameters(std::span<const ParameterSlot> slots) override;
  [[nodiscard]] double forward_macs(std::span<const Shape> inputs) const override;

  void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) override;
  void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                std::span<const GradTarget> grad_inputs, ThreadPool& pool) override;

  [[nodiscard]] const LinearOptions& options() const { return options_; }
  [[nodiscard]] ParameterSlot weight() const { return weight_; }
  [[nodiscard]] ParameterSlot bias() const { return bias_; }

 private:
  LinearOptions options_;
  ParameterSlot weight_;  // [in][out]
  ParameterSlot bias_;    // [out]

  // Scratch rebuilt each call (no state survives between forward and backward beyond the Graph's tensors):
  std::vector<const float*> input_rows_;  // [batch] sample pointers of the input
  std::vector<const float*> grad_rows_;   // [batch] sample pointers of grad_output
  AlignedFloats weight_t_;                // [out][in]: the weight transposed, for input gradients
};

}  // namespace surveyor::nn
