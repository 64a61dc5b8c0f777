#include "common/nn/layers/flatten.hpp"

#include <nlohmann/json.hpp>

#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {

nlohmann::json Flatten::config() const { return nlohmann::json::object(); }

void Flatten::forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) {
  const Tensor& x = *inputs[0];
  output.resize(x.batch(), {1, 1, static_cast<int>(x.sample_size())});
  copy_or_add(pool, x.data(), output.data(), x.size(), false);
}

void Flatten::backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                       std::span<const GradTarget> grad_inputs, ThreadPool& pool) {
  if (grad_inputs.empty() || grad_inputs[0].tensor == nullptr) return;
  Tensor& dx = *grad_inputs[0].tensor;
  if (!grad_inputs[0].accumulate) dx.resize(inputs[0]->batch(), inputs[0]->shape());
  // the identity on values: dL/dx = dL/dy, reshaped
  copy_or_add(pool, grad_output.data(), dx.data(), output.size(), grad_inputs[0].accumulate);
}

}  // namespace surveyor::nn
