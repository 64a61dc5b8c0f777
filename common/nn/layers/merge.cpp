#include "common/nn/layers/merge.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {

nlohmann::json Add::config() const { return nlohmann::json::object(); }
nlohmann::json Concat::config() const { return nlohmann::json::object(); }
namespace {

void check_batches(const char* who, std::span<const Tensor* const> inputs) {
  if (inputs[0]->batch() != inputs[1]->batch()) {
    throw std::invalid_argument(
        fmt::format("{}: batch sizes differ ({} vs {})", who, inputs[0]->batch(), inputs[1]->batch()));
  }
}

}  // namespace

Shape Add::output_shape(std::span<const Shape> inputs) const {
  if (!(inputs[0] == inputs[1])) {
    throw std::invalid_argument(fmt::format("Add: shapes differ ({} vs {})", inputs[0].str(), inputs[1].str()));
  }
  return inputs[0];
}

void Add::forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) {
  check_batches("Add", inputs);
  const Shape shapes[] = {inputs[0]->shape(), inputs[1]->shape()};
  output.resize(inputs[0]->batch(), output_shape(shapes));
  const float* a = inputs[0]->data();
  const float* b = inputs[1]->data();
  parallel_blocks(pool, output.size(), kElementBlock, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t i = begin; i < end; ++i) output.data()[i] = a[i] + b[i];
  });
}

void Add::backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                   std::span<const GradTarget> grad_inputs, ThreadPool& pool) {
  // d(a + b)/da = d(a + b)/db = identity
  for (std::size_t i = 0; i < grad_inputs.size() && i < 2; ++i) {
    const GradTarget& target = grad_inputs[i];
    if (target.tensor == nullptr) continue;
    if (!target.accumulate) target.tensor->resize(inputs[i]->batch(), inputs[i]->shape());
    copy_or_add(pool, grad_output.data(), target.tensor->data(), output.size(), target.accumulate);
  }
}

Shape Concat::output_shape(std::span<const Shape> inputs) const {
  if (inputs[0].h != inputs[1].h || inputs[0].w != inputs[1].w) {
    throw std::invalid_argument(
        fmt::format("Concat: spatial sizes differ ({} vs {})", inputs[0].str(), inputs[1].str()));
  }
  return {inputs[0].h, inputs[0].w, inputs[0].c + inputs[1].c};
}

void Concat::forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) {
  check_batches("Concat", inputs);
  const Shape shapes[] = {inputs[0]->shape(), inputs[1]->shape()};
  const Shape out = output_shape(shapes);
  output.resize(inputs[0]->batch(), out);
  const std::size_t ca = static_cast<std::size_t>(shapes[0].c);
  const std::size_t cb = static_cast<std::size_t>(shapes[1].c);
  const std::size_t pixels = to_size(inputs[0]->batch()) * to_size(out.h) * to_size(out.w);
  parallel_blocks(pool, pixels, 1024, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t p = begin; p < end; ++p) {
      std::copy_n(inputs[0]->data() + p * ca, ca, output.data() + p * (ca + cb));
      std::copy_n(inputs[1]->data() + p * cb, cb, output.data() + p * (ca + cb) + ca);
    }
  });
}

void Concat::backward(std::span<const Tensor* const> inputs, const Tensor& /*output*/, Tensor& grad_output,
                      std::span<const GradTarget> grad_inputs, ThreadPool& pool) {
  const std::size_t ca = static_cast<std::size_t>(inputs[0]->shape().c);
  const std::size_t cb = static_cast<std::size_t>(inputs[1]->shape().c);
  const std::size_t pixels =
      to_size(inputs[0]->batch()) * to_size(inputs[0]->shape().h) * to_size(inputs[0]->shape().w);
  for (std::size_t i = 0; i < grad_inputs.size() && i < 2; ++i) {
    const GradTarget& target = grad_inputs[i];
    if (target.tensor == nullptr) continue;
    if (!target.accumulate) target.tensor->resize(inputs[i]->batch(), inputs[i]->shape());
    const std::size_t c = i == 0 ? ca : cb;
    const std::size_t offset = i == 0 ? 0 : ca;
    // the gradient of a channel slice is that slice of the output gradient
    parallel_blocks(pool, pixels, 1024, [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t p = begin; p < end; ++p) {
        const float* from = grad_output.data() + p * (ca + cb) + offset;
        float* to = target.tensor->data() + p * c;
        for (std::size_t k = 0; k < c; ++k) to[k] = target.accumulate ? to[k] + from[k] : from[k];
      }
    });
  }
}

}  // namespace surveyor::nn
