#include "common/nn/layers/conv_transpose2d.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/nn/kernels/gemm.hpp"
#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {
namespace {

constexpr int kColRows = 64;             // input pixels whose patches are computed, then scattered, at once
constexpr int kSamplePositions = 2048;   // input pixels per forward task (whole samples: disjoint canvases)
constexpr std::size_t kGradRows = 1024;  // input pixels per weight-gradient task
constexpr std::size_t kInputRows = 192;  // input pixels per input-gradient task
constexpr std::size_t kBiasRows = 4096;  // output pixels per bias-gradient task

}  // namespace

ConvTranspose2d::ConvTranspose2d(const ConvTranspose2dOptions& options) : options_(options) {
  if (options.in_channels < 1 || options.out_channels < 1 || options.kernel < 1 || options.stride < 1 ||
      options.padding < 0 || options.output_padding < 0 || options.output_padding >= options.stride) {
    throw std::invalid_argument(
        fmt::format("ConvTranspose2d: bad options in={} out={} kernel={} stride={} padding={} output_padding={}",
                    options.in_channels, options.out_channels, options.kernel, options.stride, options.padding,
                    options.output_padding));
  }
}

nlohmann::json ConvTranspose2d::config() const {
  return {{"in_channels", options_.in_channels},
          {"out_channels", options_.out_channels},
          {"kernel", options_.kernel},
          {"stride", options_.stride},
          {"padding", options_.padding},
          {"output_padding", options_.output_padding},
          {"relu", options_.activation == Activation::kRelu}};
}

Shape ConvTranspose2d::output_shape(std::span<const Shape> inputs) const {
  const Shape& in = inputs[0];
  if (in.c != options_.in_channels) {
    throw std::invalid_argument(
        fmt::format("ConvTranspose2d: input {} has {} channels, expected {}", in.str(), in.c, options_.in_channels));
  }
  const int extra = options_.kernel + options_.output_padding - 2 * options_.padding;
  const Shape out{(in.h - 1) * options_.stride + extra, (in.w - 1) * options_.stride + extra, options_.out_channels};
  if (out.h < 1 || out.w < 1) {
    throw std::invalid_argument(fmt::format("ConvTranspose2d: input {} gives an empty output", in.str()));
  }
  return out;
}

std::vector<ParameterSpec> ConvTranspose2d::parameter_specs() const {
  return {{"weight", {options_.in_channels, options_.kernel, options_.kernel, options_.out_channels}},
          {"bias", {options_.out_channels}}};
}

void ConvTranspose2d::bind_parameters(std::span<const ParameterSlot> slots) {
  weight_ = slots[0];
  bias_ = slots[1];
}

double ConvTranspose2d::forward_macs(std::span<const Shape> inputs) const {
  return static_cast<double>(inputs[0].h) * inputs[0].w * options_.in_channels * patch_size();
}

ConvTranspose2d::Geometry ConvTranspose2d::geometry(const Tensor& input) const {
  const Shape in = input.shape();
  const Shape out = output_shape(std::span<const Shape>(&in, 1));
  const int reach_h = (in.h - 1) * options_.stride + options_.kernel;  // rows the patches touch
  const int reach_w = (in.w - 1) * options_.stride + options_.kernel;
  return {input.batch(),
          in.h,
          in.w,
          out.h,
          out.w,
          std::max(reach_h, out.h + options_.padding),
          std::max(reach_w, out.w + options_.padding)};
}

void ConvTranspose2d::prepare_canvas_rows(const Geometry& g) {
  const int cout = options_.out_channels;
  const std::ptrdiff_t row_stride = static_cast<std::ptrdiff_t>(g.canvas_w) * cout;
  canvas_rows_.resize(static_cast<std::size_t>(g.positions()));
  std::size_t p = 0;
  for (int n = 0; n < g.batch; ++n) {
    for (int y = 0; y < g.in_h; ++y) {
      for (int x = 0; x < g.in_w; ++x) {
        canvas_rows_[p++] = canvas_.sample(n) + y * options_.stride * row_stride + x * options_.stride * cout;
      }
    }
  }
}

void ConvTranspose2d::forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) {
  const Tensor& input = *inputs[0];
  const Geometry g = geometry(input);
  const int cin = options_.in_channels;
  const int cout = options_.out_channels;
  const int k_total = patch_size();
  const int run = options_.kernel * cout;  // floats per kernel row of a patch
  const int pad = options_.padding;
  canvas_.resize(g.batch, {g.canvas_h, g.canvas_w, cout});
  output.resize(g.batch, {g.out_h, g.out_w, cout});
  prepare_canvas_rows(g);
  input_rows_.resize(static_cast<std::size_t>(g.positions()));
  for (std::size_t p = 0; p < input_rows_.size(); ++p)
    input_rows_[p] = input.data() + p * static_cast<std::size_t>(cin);

  const std::ptrdiff_t row_stride = static_cast<std::ptrdiff_t>(g.canvas_w) * cout;
  const int per_sample = g.in_h * g.in_w;
  const int samples_per_task = std::max(1, kSamplePositions / per_sample);
  const bool relu = options_.activation == Activation::kRelu;
  scratch_.resize(static_cast<std::size_t>(pool.threads()));
  pool.parallel_for(block_count(static_cast<std::size_t>(g.batch), static_cast<std::size_t>(samples_per_task)),
                    [&](int task, int worker) {
                      const int n0 = task * samples_per_task;
                      const int n1 = std::min(g.batch, n0 + samples_per_task);
                      std::fill_n(canvas_.sample(n0), static_cast<std::size_t>(n1 - n0) * canvas_.sample_size(), 0.0f);
                      AlignedFloats& col = scratch_[static_cast<std::size_t>(worker)];
                      col.resize(static_cast<std::size_t>(kColRows) * static_cast<std::size_t>(k_total));
                      for (int p0 = n0 * per_sample; p0 < n1 * per_sample; p0 += kColRows) {
                        const int len = std::min(kColRows, n1 * per_sample - p0);
                        // patch[p][k] = sum_i x[p][i] * w[i][k]
                        kernels::gemm_rows(len, k_total, {input_rows_.data() + p0, cin, 1, 0}, {weight_.value, k_total},
                                           col.data(), k_total, {});
                        for (int r = 0; r < len; ++r) {
                          float* to = canvas_rows_[static_cast<std::size_t>(p0 + r)];
                          const float* from =
                              col.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(k_total);
                          for (int ky = 0; ky < options_.kernel; ++ky, to += row_stride, from += run) {
                            for (int i = 0; i < run; ++i) to[i] += from[i];
                          }
                        }
                      }
                      // y[n][y][x][o] = act(canvas[n][y + pad][x + pad][o] + b[o])
                      for (int n = n0; n < n1; ++n) {
                        for (int y = 0; y < g.out_h; ++y) {
                          const float* from = canvas_.sample(n) +
                                              (to_size(y + pad) * to_size(g.canvas_w) + to_size(pad)) * to_size(cout);
                          float* to = output.sample(n) + to_size(y) * to_size(g.out_w) * to_size(cout);
                          for (int x = 0; x < g.out_w; ++x, from += cout, to += cout) {
                            for (int o = 0; o < cout; ++o) {
                              const float v = from[o] + bias_.value[o];
                              to[o] = relu ? std::max(v, 0.0f) : v;
                            }
                          }
                        }
                      }
                    });
}

void ConvTranspose2d::backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                               std::span<const GradTarget> grad_inputs, ThreadPool& pool) {
  const Tensor& input = *inputs[0];
  const Geometry g = geometry(input);
  const int cin = options_.in_channels;
  const int cout = options_.out_channels;
  const int k_total = patch_size();
  const int run = options_.kernel * cout;
  const int pad = options_.padding;
  // dL/dz = dL/dy * relu'(z), with relu'(z) = [y > 0]
  if (options_.activation == Activation::kRelu)
    relu_mask_inplace(pool, output.data(), grad_output.data(), output.size());

  // The gradient canvas: dL/dy placed where the output was cropped from, zero elsewhere (cropped-away
  // canvas cells did not influence the loss).
  canvas_.resize(g.batch, {g.canvas_h, g.canvas_w, cout});
  prepare_canvas_rows(g);
  pool.parallel_for(g.batch, [&](int n, int) {
    std::fill_n(canvas_.sample(n), canvas_.sample_size(), 0.0f);
    for (int y = 0; y < g.out_h; ++y) {
      std::copy_n(grad_output.sample(n) + to_size(y) * to_size(g.out_w) * to_size(cout),
                  to_size(g.out_w) * to_size(cout),
                  canvas_.sample(n) + (to_size(y + pad) * to_size(g.canvas_w) + to_size(pad)) * to_size(cout));
    }
  });
  const std::ptrdiff_t row_stride = static_cast<std::ptrdiff_t>(g.canvas_w) * cout;
  input_rows_.resize(static_cast<std::size_t>(g.positions()));
  for (std::size_t p = 0; p < input_rows_.size(); ++p)
    input_rows_[p] = input.data() + p * static_cast<std::size_t>(cin);

  // dL/db[o] = sum over output pixels q of dL/dz[q][o]
  const std::size_t out_pixels = to_size(g.batch) * to_size(g.out_h) * to_size(g.out_w);
  const int bias_tasks = block_count(out_pixels, kBiasRows);
  const std::size_t weight_size = static_cast<std::size_t>(cin) * static_cast<std::size_t>(k_total);
  const int weight_tasks = block_count(input_rows_.size(), kGradRows);
  partials_.resize(to_size(weight_tasks) * weight_size + to_size(bias_tasks) * to_size(cout));
  float* bias_parts = partials_.data() + static_cast<std::size_t>(weight_tasks) * weight_size;
  parallel_blocks(pool, out_pixels, kBiasRows, [&](std::size_t begin, std::size_t end, int) {
    float* db = bias_parts + begin / kBiasRows * static_cast<std::size_t>(cout);
    std::fill_n(db, cout, 0.0f);
    for (std::size_t q = begin; q < end; ++q) {
      const float* dz = grad_output.data() + q * static_cast<std::size_t>(cout);
      for (int o = 0; o < cout; ++o) db[o] += dz[o];
    }
  });
  reduce_partials(pool, bias_parts, bias_tasks, static_cast<std::size_t>(cout), bias_.grad,
                  static_cast<std::size_t>(cout));

  // dL/dw[i][k] = sum_p x[p][i] * dL/dpatch[p][k], kernel row by kernel row
  parallel_blocks(pool, input_rows_.size(), kGradRows, [&](std::size_t begin, std::size_t end, int) {
    float* part = partials_.data() + begin / kGradRows * weight_size;
    for (int ky = 0; ky < options_.kernel; ++ky) {
      kernels::gemm_at_b(cin, run, static_cast<int>(end - begin), {input_rows_.data() + begin, 0},
                         {canvas_rows_.data() + begin, ky * row_stride}, part + to_size(ky) * to_size(run), k_total,
                         false);
    }
  });
  reduce_partials(pool, partials_.data(), weight_tasks, weight_size, weight_.grad, weight_size);

  if (grad_inputs.empty() || grad_inputs[0].tensor == nullptr) return;
  Tensor& grad_input = *grad_inputs[0].tensor;
  if (!grad_inputs[0].accumulate) grad_input.resize(g.batch, input.shape());
  weight_t_.resize(weight_size);
  kernels::transpose(weight_.value, cin, k_total, k_total, weight_t_.data(), cin);
  const kernels::SegmentedRows patches{canvas_rows_.data(), run, options_.kernel, row_stride};
  const kernels::Epilogue epilogue{nullptr, false, grad_inputs[0].accumulate};
  parallel_blocks(pool, canvas_rows_.size(), kInputRows, [&](std::size_t begin, std::size_t end, int) {
    // dL/dx[p][i] = sum_k dL/dpatch[p][k] * w[i][k]
    kernels::SegmentedRows block = patches;
    block.rows += begin;
    kernels::gemm_rows(static_cast<int>(end - begin), cin, block, {weight_t_.data(), cin},
                       grad_input.data() + begin * static_cast<std::size_t>(cin), cin, epilogue);
  });
}

}  // namespace surveyor::nn
