#pragma once
// 2-D convolution on NHWC tensors, square kernel, equal stride and zero padding on both axes, optional
// fused ReLU. Computed as an implicit im2col GEMM: each output position is a list of `kernel` pointers to
// contiguous runs of kernel * in_channels input floats (see kernels/gemm.hpp), so no column matrix exists.
//
// Weight layout [kernel][kernel][in_channels][out_channels] (HWIO, as TensorFlow): row k of the
// [K = kernel*kernel*in][out] matrix is input element k of a patch. PyTorch's OIHW is weight.permute(3,2,0,1).
#include <vector>

#include "common/nn/layers/layer.hpp"

namespace surveyor::nn {

struct Conv2dOptions {
  int in_channels = 1;
  int out_channels = 1;
  int kernel = 3;
  int stride = 1;
  int padding = 0;                            // zeros on every side
  Activation activation = Activation::kNone;  // kRelu fuses max(0, .) into the output write
};

class Conv2d final : public Layer {
 public:
  explicit Conv2d(const Conv2dOptions& options);

  [[nodiscard]] std::string kind() const override { return "conv2d"; }
  [[nodiscard]] nlohmann::json config() const override;
  [[nodiscard]] Shape output_shape(std::span<const Shape> inputs) const override;
  [[nodiscard]] std::vector<ParameterSpec> parameter_specs() const override;
  void bind_parameters(std::span<const ParameterSlot> slots) override;
  [[nodiscard]] double forward_macs(std::span<const Shape> inputs) const override;

  void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) override;
  void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                std::span<const GradTarget> grad_inputs, ThreadPool& pool) override;

  [[nodiscard]] const Conv2dOptions& options() const { return options_; }
  [[nodiscard]] int patch_size() const { return options_.kernel * options_.kernel * options_.in_channels; }
  [[nodiscard]] ParameterSlot weight() const { return weight_; }
  [[nodiscard]] ParameterSlot bias() const { return bias_; }

 private:
  struct Geometry {
    int batch, in_h, in_w, out_h, out_w;
    int src_h, src_w;  // of the tensor the row pointers point into (padded when padding > 0)
    [[nodiscard]] int positions() const { return batch * out_h * out_w; }
  };
  [[nodiscard]] Geometry geometry(const Tensor& input) const;
  // Fills padded_ (if padding) and patch_rows_ for `input`.
  void prepare_rows(const Tensor& input, const Geometry& g, ThreadPool& pool);
  void weight_grads(const Geometry& g, const Tensor& grad_output, ThreadPool& pool);
  void input_grads(const Geometry& g, const Tensor& grad_output, const GradTarget& target, ThreadPool& pool);

  Conv2dOptions options_;
  ParameterSlot weight_;  // [kernel * kernel * in][out]
  ParameterSlot bias_;    // [out]

  // Cached by forward for backward:
  Tensor padded_;                         // [batch][in_h + 2p][in_w + 2p][in] (only when padding > 0)
  std::vector<const float*> patch_rows_;  // [positions]: top-left of each output position's patch
  const float* rows_base_ = nullptr;      // the tensor patch_rows_ point into (padded_ or the input)
  // Backward scratch:
  std::vector<const float*> grad_rows_;  // [positions]: rows of grad_output
  AlignedFloats partials_;               // [tasks][K * out + out]: per-task weight and bias gradients
  AlignedFloats weight_t_;               // [out][K]: the weight transposed, for input gradients
  std::vector<AlignedFloats> scratch_;   // per worker: a block of patch gradients [rows][K]
  Tensor padded_grad_;                   // [batch][in_h + 2p][in_w + 2p][in] (only when padding > 0)
};

}  // namespace surveyor::nn
