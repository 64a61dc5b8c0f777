#pragma once
// Transposed 2-D convolution ("deconvolution") on NHWC tensors: the adjoint of Conv2d with the same
// kernel, stride and padding, so it maps a Conv2d's output size back to its input size (output_padding
// picks among the input sizes a strided Conv2d maps to the same output). Output size per axis:
// (in - 1) * stride - 2 * padding + kernel + output_padding, as in PyTorch.
//
// Forward multiplies each input pixel by the weight (one GEMM row per pixel) and adds the resulting
// kernel x kernel x out patch into an output canvas; backward reads the gradient canvas through the same
// implicit-im2col row pointers Conv2d uses.
//
// Weight layout [in_channels][kernel][kernel][out_channels]; PyTorch's [in][out][kh][kw] is
// weight.permute(0, 3, 1, 2) of it.
#include <vector>

#include "common/nn/layers/layer.hpp"

namespace surveyor::nn {

struct ConvTranspose2dOptions {
  int in_channels = 1;
  int out_channels = 1;
  int kernel = 3;
  int stride = 1;
  int padding = 0;
  int output_padding = 0;  // extra rows/columns at the bottom/right; < stride
  Activation activation = Activation::kNone;
};

class ConvTranspose2d final : public Layer {
 public:
  explicit ConvTranspose2d(const ConvTranspose2dOptions& options);

  [[nodiscard]] std::string kind() const override { return "conv_transpose2d"; }
  [[nodiscard]] nlohmann::json config() const override;
  [[nodiscard]] Shape output_shape(std::span<const Shape> inputs) const override;
  [[nodiscard]] std::vector<ParameterSpec> parameter_specs() const override;
  void bind_parameters(std::span<const ParameterSlot> slots) override;
  [[nodiscard]] double forward_macs(std::span<const Shape> inputs) const override;

  void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) override;
  void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                std::span<const GradTarget> grad_inputs, ThreadPool& pool) override;

  [[nodiscard]] const ConvTranspose2dOptions& options() const { return options_; }
  [[nodiscard]] int patch_size() const { return options_.kernel * options_.kernel * options_.out_channels; }
  [[nodiscard]] ParameterSlot weight() const { return weight_; }
  [[nodiscard]] ParameterSlot bias() const { return bias_; }

 private:
  struct Geometry {
    int batch, in_h, in_w, out_h, out_w;
    int canvas_h, canvas_w;  // uncropped output: canvas (y + padding, x + padding) is output (y, x)
    [[nodiscard]] int positions() const { return batch * in_h * in_w; }
  };
  [[nodiscard]] Geometry geometry(const Tensor& input) const;
  // Fills canvas_rows_: for each input pixel, the top-left of its patch in canvas_.
  void prepare_canvas_rows(const Geometry& g);

  ConvTranspose2dOptions options_;
  ParameterSlot weight_;  // [in][kernel * kernel * out]
  ParameterSlot bias_;    // [out]

  // Scratch (forward builds the output in canvas_; backward reuses it for the gradient canvas):
  Tensor canvas_;                         // [batch][canvas_h][canvas_w][out]
  std::vector<const float*> input_rows_;  // [positions]: pixels of the input
  std::vector<float*> canvas_rows_;       // [positions]: patch origins in canvas_
  AlignedFloats weight_t_;                // [kernel * kernel * out][in]
  AlignedFloats partials_;                // per-task weight [tasks][in * K] then bias [tasks][out] gradients
  std::vector<AlignedFloats> scratch_;    // per worker: patch block [rows][K]
};

}  // namespace surveyor::nn
