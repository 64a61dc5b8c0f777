#include "common/nn/layers/conv2d.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/nn/kernels/gemm.hpp"
#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {
namespace {

// Output positions per forward task: a few GEMM row blocks, small enough to balance 2 threads at batch 1.
constexpr std::size_t kForwardRows = 192;
// Output positions per weight-gradient task (one partial gradient buffer each).
constexpr std::size_t kGradRows = 1024;
// Patch-gradient rows computed at once before they are scattered back (stays in L2).
constexpr int kColRows = 64;
// Output positions per input-gradient task (whole samples, so tasks write disjoint input regions).
constexpr int kInputGradPositions = 2048;

// Copies one NHWC sample into the middle of a zero border of `pad` cells.
void pad_sample(const float* src, int h, int w, int c, int pad, float* dst) {
  const std::size_t row = static_cast<std::size_t>(w) * static_cast<std::size_t>(c);
  const std::size_t padded_row = static_cast<std::size_t>(w + 2 * pad) * static_cast<std::size_t>(c);
  const std::size_t side = static_cast<std::size_t>(pad) * static_cast<std::size_t>(c);
  for (int y = 0; y < h + 2 * pad; ++y) {
    float* out = dst + static_cast<std::size_t>(y) * padded_row;
    if (y < pad || y >= h + pad) {
      std::fill_n(out, padded_row, 0.0f);
      continue;
    }
    std::fill_n(out, side, 0.0f);
    std::copy_n(src + static_cast<std::size_t>(y - pad) * row, row, out + side);
    std::fill_n(out + side + row, side, 0.0f);
  }
}

}  // namespace

Conv2d::Conv2d(const Conv2dOptions& options) : options_(options) {
  if (options.in_channels < 1 || options.out_channels < 1 || options.kernel < 1 || options.stride < 1 ||
      options.padding < 0) {
    throw std::invalid_argument(fmt::format("Conv2d: bad options in={} out={} kernel={} stride={} padding={}",
                                            options.in_channels, options.out_channels, options.kernel, options.stride,
                                            options.padding));
  }
}

nlohmann::json Conv2d::config() const {
  return {{"in_channels", options_.in_channels}, {"out_channels", options_.out_channels},
          {"kernel", options_.kernel},           {"stride", options_.stride},
          {"padding", options_.padding},         {"relu", options_.activation == Activation::kRelu}};
}

Shape Conv2d::output_shape(std::span<const Shape> inputs) const {
  const Shape& in = inputs[0];
  if (in.c != options_.in_channels) {
    throw std::invalid_argument(
        fmt::format("Conv2d: input {} has {} channels, expected {}", in.str(), in.c, options_.in_channels));
  }
  const int span_h = in.h + 2 * options_.padding;
  const int span_w = in.w + 2 * options_.padding;
  if (span_h < options_.kernel || span_w < options_.kernel) {
    throw std::invalid_argument(fmt::format("Conv2d: input {} smaller than kernel {}", in.str(), options_.kernel));
  }
  return {(span_h - options_.kernel) / options_.stride + 1, (span_w - options_.kernel) / options_.stride + 1,
          options_.out_channels};
}

std::vector<ParameterSpec> Conv2d::parameter_specs() const {
  return {{"weight", {options_.kernel, options_.kernel, options_.in_channels, options_.out_channels}},
          {"bias", {options_.out_channels}}};
}

void Conv2d::bind_parameters(std::span<const ParameterSlot> slots) {
  weight_ = slots[0];
  bias_ = slots[1];
}

double Conv2d::forward_macs(std::span<const Shape> inputs) const {
  const Shape out = output_shape(inputs);
  return static_cast<double>(out.h) * out.w * out.c * patch_size();
}

Conv2d::Geometry Conv2d::geometry(const Tensor& input) const {
  const Shape in = input.shape();
  const Shape out = output_shape(std::span<const Shape>(&in, 1));
  return {input.batch(), in.h, in.w, out.h, out.w, in.h + 2 * options_.padding, in.w + 2 * options_.padding};
}

void Conv2d::prepare_rows(const Tensor& input, const Geometry& g, ThreadPool& pool) {
  const int c = options_.in_channels;
  const int pad = options_.padding;
  const float* src = input.data();
  if (pad > 0) {
    padded_.resize(g.batch, {g.src_h, g.src_w, c});
    pool.parallel_for(g.batch,
                      [&](int n, int) { pad_sample(input.sample(n), g.in_h, g.in_w, c, pad, padded_.sample(n)); });
    src = padded_.data();
  }
  rows_base_ = src;
  const std::ptrdiff_t row_stride = static_cast<std::ptrdiff_t>(g.src_w) * c;
  const std::ptrdiff_t sample_stride = row_stride * g.src_h;
  patch_rows_.resize(static_cast<std::size_t>(g.positions()));
  std::size_t p = 0;
  for (int n = 0; n < g.batch; ++n) {
    for (int oy = 0; oy < g.out_h; ++oy) {
      for (int ox = 0; ox < g.out_w; ++ox) {
        patch_rows_[p++] = src + n * sample_stride + oy * options_.stride * row_stride + ox * options_.stride * c;
      }
    }
  }
}

void Conv2d::forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) {
  const Tensor& input = *inputs[0];
  const Geometry g = geometry(input);
  prepare_rows(input, g, pool);
  output.resize(g.batch, {g.out_h, g.out_w, options_.out_channels});
  const int cout = options_.out_channels;
  const kernels::SegmentedRows patches{patch_rows_.data(), options_.kernel * options_.in_channels, options_.kernel,
                                       static_cast<std::ptrdiff_t>(g.src_w) * options_.in_channels};
  const kernels::Epilogue epilogue{bias_.value, options_.activation == Activation::kRelu, false};
  float* out = output.data();
  parallel_blocks(pool, patch_rows_.size(), kForwardRows, [&](std::size_t begin, std::size_t end, int) {
    // y[p][o] = b[o] + sum_k patch[p][k] * w[k][o]   for p in [begin, end)
    kernels::SegmentedRows block = patches;
    block.rows += begin;
    kernels::gemm_rows(static_cast<int>(end - begin), cout, block, {weight_.value, cout},
                       out + begin * static_cast<std::size_t>(cout), cout, epilogue);
  });
}

void Conv2d::backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                      std::span<const GradTarget> grad_inputs, ThreadPool& pool) {
  const Geometry g = geometry(*inputs[0]);
  // dL/dz = dL/dy * relu'(z), with relu'(z) = [y > 0]
  if (options_.activation == Activation::kRelu)
    relu_mask_inplace(pool, output.data(), grad_output.data(), output.size());
  const int cout = options_.out_channels;
  grad_rows_.resize(static_cast<std::size_t>(g.positions()));
  for (std::size_t p = 0; p < grad_rows_.size(); ++p)
    grad_rows_[p] = grad_output.data() + p * static_cast<std::size_t>(cout);
  weight_grads(g, grad_output, pool);
  if (!grad_inputs.empty() && grad_inputs[0].tensor != nullptr) input_grads(g, grad_output, grad_inputs[0], pool);
}

void Conv2d::weight_grads(const Geometry& g, const Tensor& /*grad_output*/, ThreadPool& pool) {
  const int cout = options_.out_channels;
  const int run = options_.kernel * options_.in_channels;  // floats per kernel row of a patch
  const std::size_t weight_size = static_cast<std::size_t>(patch_size()) * static_cast<std::size_t>(cout);
  const std::size_t stride = weight_size + static_cast<std::size_t>(cout);
  const std::ptrdiff_t row_stride = static_cast<std::ptrdiff_t>(g.src_w) * options_.in_channels;
  const int tasks = block_count(grad_rows_.size(), kGradRows);
  partials_.resize(static_cast<std::size_t>(tasks) * stride);
  parallel_blocks(pool, grad_rows_.size(), kGradRows, [&](std::size_t begin, std::size_t end, int) {
    float* part = partials_.data() + begin / kGradRows * stride;
    const int len = static_cast<int>(end - begin);
    for (int ky = 0; ky < options_.kernel; ++ky) {
      // dL/dw[k][o] = sum_p patch[p][k] * dL/dz[p][o], for the k of kernel row ky
      kernels::gemm_at_b(run, cout, len, {patch_rows_.data() + begin, ky * row_stride}, {grad_rows_.data() + begin, 0},
                         part + to_size(ky) * to_size(run) * to_size(cout), cout, false);
    }
    // dL/db[o] = sum_p dL/dz[p][o]
    float* db = part + weight_size;
    std::fill_n(db, cout, 0.0f);
    for (std::size_t p = begin; p < end; ++p) {
      for (int o = 0; o < cout; ++o) db[o] += grad_rows_[p][o];
    }
  });
  reduce_partials(pool, partials_.data(), tasks, stride, weight_.grad, weight_size);
  reduce_partials(pool, partials_.data() + weight_size, tasks, stride, bias_.grad, static_cast<std::size_t>(cout));
}

void Conv2d::input_grads(const Geometry& g, const Tensor& /*grad_output*/, const GradTarget& target, ThreadPool& pool) {
  const int cin = options_.in_channels;
  const int cout = options_.out_channels;
  const int k_total = patch_size();
  const int run = options_.kernel * cin;
  const int pad = options_.padding;
  Tensor& grad_input = *target.tensor;
  if (!target.accumulate) grad_input.resize(g.batch, {g.in_h, g.in_w, cin});
  weight_t_.resize(static_cast<std::size_t>(k_total) * static_cast<std::size_t>(cout));
  kernels::transpose(weight_.value, k_total, cout, cout, weight_t_.data(), k_total);

  // Patch gradients are scattered into a buffer laid out like the tensor the patch rows point into: the
  // padded copy when there is padding (cropped afterwards), else the input gradient itself.
  float* dst_base = grad_input.data();
  if (pad > 0) {
    padded_grad_.resize(g.batch, {g.src_h, g.src_w, cin});
    dst_base = padded_grad_.data();
  }
  const bool clear_first = pad > 0 || !target.accumulate;
  const std::ptrdiff_t row_stride = static_cast<std::ptrdiff_t>(g.src_w) * cin;
  const std::size_t src_sample = static_cast<std::size_t>(g.src_h) * static_cast<std::size_t>(row_stride);
  const int per_sample = g.out_h * g.out_w;
  const int samples_per_task = std::max(1, kInputGradPositions / per_sample);
  scratch_.resize(static_cast<std::size_t>(pool.threads()));
  pool.parallel_for(block_count(static_cast<std::size_t>(g.batch), static_cast<std::size_t>(samples_per_task)),
                    [&](int task, int worker) {
                      const int n0 = task * samples_per_task;
                      const int n1 = std::min(g.batch, n0 + samples_per_task);
                      if (clear_first) {
                        std::fill_n(dst_base + static_cast<std::size_t>(n0) * src_sample,
                                    static_cast<std::size_t>(n1 - n0) * src_sample, 0.0f);
                      }
                      AlignedFloats& col = scratch_[static_cast<std::size_t>(worker)];
                      col.resize(static_cast<std::size_t>(kColRows) * static_cast<std::size_t>(k_total));
                      for (int p0 = n0 * per_sample; p0 < n1 * per_sample; p0 += kColRows) {
                        const int len = std::min(kColRows, n1 * per_sample - p0);
                        // dL/dpatch[p][k] = sum_o dL/dz[p][o] * w[k][o]
                        const kernels::SegmentedRows grads{grad_rows_.data() + p0, cout, 1, 0};
                        kernels::gemm_rows(len, k_total, grads, {weight_t_.data(), k_total}, col.data(), k_total, {});
                        for (int r = 0; r < len; ++r) {
                          // Each patch element is one input element: dL/dx[i] = sum over patches holding i of
                          // dL/dpatch.
                          float* to = dst_base + (patch_rows_[static_cast<std::size_t>(p0 + r)] - rows_base_);
                          const float* from =
                              col.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(k_total);
                          for (int ky = 0; ky < options_.kernel; ++ky, to += row_stride, from += run) {
                            for (int i = 0; i < run; ++i) to[i] += from[i];
                          }
                        }
                      }
                      if (pad == 0) return;
                      const std::size_t count = static_cast<std::size_t>(g.in_w) * static_cast<std::size_t>(cin);
                      for (int n = n0; n < n1; ++n) {
                        for (int y = 0; y < g.in_h; ++y) {
                          const float* from = padded_grad_.sample(n) +
                                              (to_size(y + pad) * to_size(g.src_w) + to_size(pad)) * to_size(cin);
                          float* to = grad_input.sample(n) + static_cast<std::size_t>(y) * count;
                          if (target.accumulate) {
                            for (std::size_t i = 0; i < count; ++i) to[i] += from[i];
                          } else {
                            std::copy_n(from, count, to);
                          }
                        }
                      }
                    });
}

}  // namespace surveyor::nn
