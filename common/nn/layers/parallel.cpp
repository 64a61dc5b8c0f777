#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {

void relu_mask_inplace(ThreadPool& pool, const float* output, float* grad, std::size_t count) {
  parallel_blocks(pool, count, kElementBlock, [&](std::size_t begin, std::size_t end, int) {
    // d relu(z)/dz = 1 where the output is positive, else 0.
    for (std::size_t i = begin; i < end; ++i) grad[i] = output[i] > 0.0f ? grad[i] : 0.0f;
  });
}

void copy_or_add(ThreadPool& pool, const float* src, float* dst, std::size_t count, bool accumulate) {
  parallel_blocks(pool, count, kElementBlock, [&](std::size_t begin, std::size_t end, int) {
    if (accumulate) {
      for (std::size_t i = begin; i < end; ++i) dst[i] += src[i];
    } else {
      for (std::size_t i = begin; i < end; ++i) dst[i] = src[i];
    }
  });
}

void reduce_partials(ThreadPool& pool, const float* partials, int parts, std::size_t stride, float* dst,
                     std::size_t count) {
  parallel_blocks(pool, count, kElementBlock, [&](std::size_t begin, std::size_t end, int) {
    for (int t = 0; t < parts; ++t) {
      const float* part = partials + static_cast<std::size_t>(t) * stride;
      for (std::size_t i = begin; i < end; ++i) dst[i] += part[i];
    }
  });
}

}  // namespace surveyor::nn
