#pragma once
// The interface every layer implements. A layer owns no activations of the graph: the Graph keeps each
// node's output until the next forward and hands inputs and output back to backward, which is the cache
// most layers need. Layer-private caches (a padded input, row pointers) are documented in each layer.
//
// Conventions: batch-first NHWC float32 (common/nn/tensor.hpp); backward *accumulates* parameter gradients
// (the caller zeroes them once per step) and never divides by the batch size (the loss owns averaging).
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "common/nn/tensor.hpp"
#include "common/nn/thread_pool.hpp"

namespace surveyor::nn {

// Where backward writes the gradient with respect to one input.
struct GradTarget {
  Tensor* tensor = nullptr;  // null: this input needs no gradient (the observation, for instance)
  bool accumulate = false;   // add to the tensor (an output feeding several layers) instead of overwriting
};

// A parameter tensor a layer needs; the Graph allocates it in its ParameterStore as "<node>.<name>".
struct ParameterSpec {
  std::string name;
  std::vector<int> shape;
};

// A layer's view of one allocated parameter tensor.
struct ParameterSlot {
  float* value = nullptr;
  float* grad = nullptr;
  std::size_t size = 0;
};

enum class Activation { kNone, kRelu };

class Layer {
 public:
  virtual ~Layer() = default;

  [[nodiscard]] virtual std::string kind() const = 0;       // "conv2d", "linear", ...
  [[nodiscard]] virtual nlohmann::json config() const = 0;  // hyperparameters, for the architecture record
  [[nodiscard]] virtual int arity() const { return 1; }     // number of inputs
  // Per-sample output shape for these input shapes; throws std::invalid_argument naming the layer if they
  // do not fit.
  [[nodiscard]] virtual Shape output_shape(std::span<const Shape> inputs) const = 0;
  [[nodiscard]] virtual std::vector<ParameterSpec> parameter_specs() const { return {}; }
  // Called once by the Graph with one slot per parameter_specs() entry, in the same order.
  virtual void bind_parameters(std::span<const ParameterSlot> /*slots*/) {}
  // Multiply-adds per sample of one forward pass (for GFLOP/s reports).
  [[nodiscard]] virtual double forward_macs(std::span<const Shape> /*inputs*/) const { return 0.0; }

  // output = f(inputs); resizes output.
  virtual void forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) = 0;
  // Given dL/d(output) in grad_output (which it may overwrite), adds dL/d(parameters) to the parameter
  // gradients and writes dL/d(input i) into grad_inputs[i] where its tensor is not null. `inputs` and
  // `output` are those of the latest forward.
  virtual void backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                        std::span<const GradTarget> grad_inputs, ThreadPool& pool) = 0;
};

}  // namespace surveyor::nn
