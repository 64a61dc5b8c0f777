#pragma once
// Helpers that cut a range into fixed-size blocks for ThreadPool::parallel_for. Block boundaries depend
// only on the range and the block size, never on the thread count (see thread_pool.hpp on determinism).
#include <algorithm>
#include <cstddef>

#include "common/nn/thread_pool.hpp"

namespace surveyor::nn {

[[nodiscard]] inline int block_count(std::size_t total, std::size_t block) {
  return static_cast<int>((total + block - 1) / block);
}

// fn(begin, end, worker) for consecutive blocks [begin, end) of [0, total).
template <class Fn>
void parallel_blocks(ThreadPool& pool, std::size_t total, std::size_t block, Fn&& fn) {
  pool.parallel_for(block_count(total, block), [&](int task, int worker) {
    const std::size_t begin = static_cast<std::size_t>(task) * block;
    fn(begin, std::min(total, begin + block), worker);
  });
}

// Elementwise y[i] op= ... over a large array in blocks of 16K floats (fits L1/L2, amortises the fork).
inline constexpr std::size_t kElementBlock = 16384;

// Applies the output's gradient mask of a fused ReLU: grad[i] = 0 where output[i] <= 0.
void relu_mask_inplace(ThreadPool& pool, const float* output, float* grad, std::size_t count);

// dst (+)= src over count floats; overwrite when !accumulate.
void copy_or_add(ThreadPool& pool, const float* src, float* dst, std::size_t count, bool accumulate);

// dst[e] += sum over t < parts of partials[t * stride + e], summed in t order, for e < count.
void reduce_partials(ThreadPool& pool, const float* partials, int parts, std::size_t stride, float* dst,
                     std::size_t count);

}  // namespace surveyor::nn
