#include "common/nn/parameters.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace surveyor::nn {

int ParameterStore::add(std::string name, std::vector<int> shape) {
  if (allocated_) throw std::logic_error(fmt::format("ParameterStore::add({}): store already allocated", name));
  if (find(name) >= 0) throw std::invalid_argument(fmt::format("ParameterStore::add: duplicate name '{}'", name));
  std::size_t size = 1;
  for (int d : shape) {
    if (d <= 0) throw std::invalid_argument(fmt::format("ParameterStore::add({}): bad shape {}", name, shape));
    size *= static_cast<std::size_t>(d);
  }
  layout_.push_back(ParameterInfo{std::move(name), std::move(shape), next_offset_, size});
  next_offset_ += (size + kAlignment - 1) / kAlignment * kAlignment;
  return static_cast<int>(layout_.size()) - 1;
}

void ParameterStore::allocate() {
  if (allocated_) return;
  values_.assign(next_offset_, 0.0f);
  grads_.assign(next_offset_, 0.0f);
  allocated_ = true;
}

std::size_t ParameterStore::parameter_count() const {
  return std::accumulate(layout_.begin(), layout_.end(), std::size_t{0},
                         [](std::size_t sum, const ParameterInfo& p) { return sum + p.size; });
}

int ParameterStore::find(std::string_view name) const {
  for (std::size_t i = 0; i < layout_.size(); ++i) {
    if (layout_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

void ParameterStore::require_allocated(const char* what) const {
  if (!allocated_) throw std::logic_error(fmt::format("ParameterStore::{}: store not allocated", what));
}

std::span<float> ParameterStore::value(int index) {
  require_allocated("value");
  const auto& p = layout_.at(static_cast<std::size_t>(index));
  return {values_.data() + p.offset, p.size};
}
std::span<const float> ParameterStore::value(int index) const {
  require_allocated("value");
  const auto& p = layout_.at(static_cast<std::size_t>(index));
  return {values_.data() + p.offset, p.size};
}
std::span<float> ParameterStore::grad(int index) {
  require_allocated("grad");
  const auto& p = layout_.at(static_cast<std::size_t>(index));
  return {grads_.data() + p.offset, p.size};
}
std::span<const float> ParameterStore::grad(int index) const {
  require_allocated("grad");
  const auto& p = layout_.at(static_cast<std::size_t>(index));
  return {grads_.data() + p.offset, p.size};
}

void ParameterStore::zero_grads() { std::fill(grads_.begin(), grads_.end(), 0.0f); }

bool ParameterStore::same_layout(const ParameterStore& other) const {
  if (layout_.size() != other.layout_.size() || flat_size() != other.flat_size()) return false;
  for (std::size_t i = 0; i < layout_.size(); ++i) {
    const auto& a = layout_[i];
    const auto& b = other.layout_[i];
    if (a.name != b.name || a.shape != b.shape || a.offset != b.offset) return false;
  }
  return true;
}

void ParameterStore::copy_values_from(const ParameterStore& other) {
  if (!same_layout(other)) throw std::invalid_argument("ParameterStore::copy_values_from: layouts differ");
  std::copy(other.values_.begin(), other.values_.end(), values_.begin());
}

void ParameterStore::set_values(std::span<const float> flat) {
  require_allocated("set_values");
  if (flat.size() != values_.size()) {
    throw std::invalid_argument(
        fmt::format("ParameterStore::set_values: got {} floats, layout has {}", flat.size(), values_.size()));
  }
  std::copy(flat.begin(), flat.end(), values_.begin());
}

}  // namespace surveyor::nn
