#pragma once
// Batch-first float32 tensors. Images are stored NHWC (channels last): for a conv layer the patch of one
// output position is then a few contiguous runs of kernel_w * channels floats, so convolutions run on
// pointers into the input instead of an im2col copy, and a conv output [positions][channels] is already
// the next layer's input. A feature vector is a 1 x 1 x features image.
#include <cstddef>
#include <new>
#include <span>
#include <string>
#include <vector>

namespace surveyor::nn {

// int -> size_t for index arithmetic on sizes and indices that are never negative.
[[nodiscard]] constexpr std::size_t to_size(int v) { return static_cast<std::size_t>(v); }

// 64-byte aligned allocation, so that AVX-512 loads of a row start on a cache line.
template <class T>
struct CacheAlignedAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlignment{64};
  CacheAlignedAllocator() = default;
  template <class U>
  explicit CacheAlignedAllocator(const CacheAlignedAllocator<U>& /*other*/) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlignment)); }
  void deallocate(T* p, std::size_t /*n*/) { ::operator delete(p, kAlignment); }
  template <class U>
  bool operator==(const CacheAlignedAllocator<U>& /*other*/) const {
    return true;
  }
};

using AlignedFloats = std::vector<float, CacheAlignedAllocator<float>>;

// The shape of one sample: height x width x channels.
struct Shape {
  int h = 1;
  int w = 1;
  int c = 1;

  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(h) * static_cast<std::size_t>(w) * static_cast<std::size_t>(c);
  }
  [[nodiscard]] std::string str() const;  // "64x64x1"
  friend bool operator==(const Shape&, const Shape&) = default;
};

// [batch][h][w][c] floats, contiguous. Resizing keeps the allocation when it shrinks or stays, so the
// buffers a network reuses every step are allocated once.
class Tensor {
 public:
  Tensor() = default;
  Tensor(int batch, Shape shape) { resize(batch, shape); }

  // New elements (if the tensor grows) are zero; existing ones keep whatever they held.
  void resize(int batch, Shape shape);
  void set_zero();

  [[nodiscard]] int batch() const { return batch_; }
  [[nodiscard]] const Shape& shape() const { return shape_; }
  [[nodiscard]] std::size_t sample_size() const { return shape_.size(); }
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(batch_) * shape_.size(); }

  [[nodiscard]] float* data() { return data_.data(); }
  [[nodiscard]] const float* data() const { return data_.data(); }
  [[nodiscard]] float* sample(int i) { return data_.data() + static_cast<std::size_t>(i) * shape_.size(); }
  [[nodiscard]] const float* sample(int i) const { return data_.data() + static_cast<std::size_t>(i) * shape_.size(); }
  [[nodiscard]] std::span<float> values() { return {data_.data(), size()}; }
  [[nodiscard]] std::span<const float> values() const { return {data_.data(), size()}; }
  [[nodiscard]] float& at(int n, int y, int x, int ch) { return data_[index(n, y, x, ch)]; }
  [[nodiscard]] float at(int n, int y, int x, int ch) const { return data_[index(n, y, x, ch)]; }

 private:
  [[nodiscard]] std::size_t index(int n, int y, int x, int ch) const {
    return ((static_cast<std::size_t>(n) * static_cast<std::size_t>(shape_.h) + static_cast<std::size_t>(y)) *
                static_cast<std::size_t>(shape_.w) +
            static_cast<std::size_t>(x)) *
               static_cast<std::size_t>(shape_.c) +
           static_cast<std::size_t>(ch);
  }

  int batch_ = 0;
  Shape shape_{};
  AlignedFloats data_;
};

}  // namespace surveyor::nn
