#include "common/nn/tensor.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace surveyor::nn {

std::string Shape::str() const { return fmt::format("{}x{}x{}", h, w, c); }

void Tensor::resize(int batch, Shape shape) {
  if (batch < 0 || shape.h < 0 || shape.w < 0 || shape.c < 0) {
    throw std::invalid_argument(fmt::format("Tensor::resize: negative size {} x {}", batch, shape.str()));
  }
  batch_ = batch;
  shape_ = shape;
  const std::size_t needed = size();
  if (data_.size() < needed) data_.resize(needed, 0.0f);
}

void Tensor::set_zero() { std::fill_n(data_.data(), size(), 0.0f); }

}  // namespace surveyor::nn
