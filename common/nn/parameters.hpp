#pragma once
// All parameters of a model in one contiguous float buffer, and all their gradients in a second one with
// the same layout. Layers hold pointers into these buffers, so the whole model can be broadcast, copied,
// clipped or stepped by the optimiser as one flat vector, with `layout()` saying which range is which tensor.
//
// Each tensor starts at a multiple of kAlignment floats (64 bytes) so its rows can be loaded aligned; the
// few padding floats between tensors are zero and stay zero (their gradient is always zero).
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/nn/tensor.hpp"

namespace surveyor::nn {

struct ParameterInfo {
  std::string name;        // "conv1.weight"
  std::vector<int> shape;  // the tensor's shape as saved in checkpoints
  std::size_t offset = 0;  // first float in the flat buffers
  std::size_t size = 0;    // number of floats (product of shape)
};

class ParameterStore {
 public:
  static constexpr std::size_t kAlignment = 16;

  // Registers a tensor before allocate(); returns its index. Names must be unique.
  int add(std::string name, std::vector<int> shape);
  // Allocates both buffers (zero-filled). No tensor can be added afterwards.
  void allocate();
  [[nodiscard]] bool allocated() const { return allocated_; }

  [[nodiscard]] const std::vector<ParameterInfo>& layout() const { return layout_; }
  [[nodiscard]] std::size_t flat_size() const { return values_.size(); }
  // Sum of the tensor sizes (the flat size without padding).
  [[nodiscard]] std::size_t parameter_count() const;
  // Index of the tensor called `name`, or -1.
  [[nodiscard]] int find(std::string_view name) const;

  // The flat buffers, padding included.
  [[nodiscard]] std::span<float> values() { return {values_.data(), values_.size()}; }
  [[nodiscard]] std::span<const float> values() const { return {values_.data(), values_.size()}; }
  [[nodiscard]] std::span<float> grads() { return {grads_.data(), grads_.size()}; }
  [[nodiscard]] std::span<const float> grads() const { return {grads_.data(), grads_.size()}; }

  // One tensor's slice of each buffer.
  [[nodiscard]] std::span<float> value(int index);
  [[nodiscard]] std::span<const float> value(int index) const;
  [[nodiscard]] std::span<float> grad(int index);
  [[nodiscard]] std::span<const float> grad(int index) const;

  void zero_grads();
  // Copies all values from `other`, which must have the same layout (names, shapes, offsets).
  void copy_values_from(const ParameterStore& other);
  // Replaces all values from a flat buffer of flat_size() floats (a broadcast copy of values()).
  void set_values(std::span<const float> flat);
  [[nodiscard]] bool same_layout(const ParameterStore& other) const;

 private:
  void require_allocated(const char* what) const;

  std::vector<ParameterInfo> layout_;
  std::size_t next_offset_ = 0;
  bool allocated_ = false;
  AlignedFloats values_;
  AlignedFloats grads_;
};

}  // namespace surveyor::nn
