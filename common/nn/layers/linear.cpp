#include "common/nn/layers/linear.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/nn/kernels/gemm.hpp"
#include "common/nn/layers/parallel.hpp"

namespace surveyor::nn {
namespace {

// Task tiles over [rows][columns] of a product; sized so that batch 1 still splits across columns and a
// tile's slice of the weight (in x kColumns floats) stays in L2.
constexpr int kRows = 96;
constexpr int kColumns = 128;

void rows_of(const Tensor& t, std::vector<const float*>& rows) {
  rows.resize(static_cast<std::size_t>(t.batch()));
  for (int i = 0; i < t.batch(); ++i) rows[static_cast<std::size_t>(i)] = t.sample(i);
}

// fn(row0, rows, col0, cols) over a grid of tiles covering [m][n].
template <class Fn>
void parallel_tiles(ThreadPool& pool, int m, int n, int tile_m, int tile_n, Fn&& fn) {
  const int tiles_m = (m + tile_m - 1) / tile_m;
  const int tiles_n = (n + tile_n - 1) / tile_n;
  pool.parallel_for(tiles_m * tiles_n, [&](int task, int) {
    const int r0 = task / tiles_n * tile_m;
    const int c0 = task % tiles_n * tile_n;
    fn(r0, std::min(tile_m, m - r0), c0, std::min(tile_n, n - c0));
  });
}

}  // namespace

Linear::Linear(const LinearOptions& options) : options_(options) {
  if (options.in_features < 1 || options.out_features < 1) {
    throw std::invalid_argument(
        fmt::format("Linear: bad sizes in={} out={}", options.in_features, options.out_features));
  }
}

nlohmann::json Linear::config() const {
  return {{"in_features", options_.in_features},
          {"out_features", options_.out_features},
          {"relu", options_.activation == Activation::kRelu}};
}

Shape Linear::output_shape(std::span<const Shape> inputs) const {
  if (inputs[0].size() != static_cast<std::size_t>(options_.in_features)) {
    throw std::invalid_argument(fmt::format("Linear: input {} has {} features, expected {}", inputs[0].str(),
                                            inputs[0].size(), options_.in_features));
  }
  return {1, 1, options_.out_features};
}

std::vector<ParameterSpec> Linear::parameter_specs() const {
  return {{"weight", {options_.in_features, options_.out_features}}, {"bias", {options_.out_features}}};
}

void Linear::bind_parameters(std::span<const ParameterSlot> slots) {
  weight_ = slots[0];
  bias_ = slots[1];
}

double Linear::forward_macs(std::span<const Shape> /*inputs*/) const {
  return static_cast<double>(options_.in_features) * options_.out_features;
}

void Linear::forward(std::span<const Tensor* const> inputs, Tensor& output, ThreadPool& pool) {
  const Tensor& input = *inputs[0];
  const Shape in_shape = input.shape();
  const Shape out_shape = output_shape(std::span<const Shape>(&in_shape, 1));
  const int batch = input.batch();
  const int in = options_.in_features;
  const int out = options_.out_features;
  output.resize(batch, out_shape);
  rows_of(input, input_rows_);
  const kernels::Epilogue epilogue{bias_.value, options_.activation == Activation::kRelu, false};
  parallel_tiles(pool, batch, out, kRows, kColumns, [&](int r0, int rows, int c0, int cols) {
    // y[i][o] = b[o] + sum_k x[i][k] * w[k][o]
    kernels::Epilogue e = epilogue;
    e.bias = epilogue.bias + c0;
    kernels::gemm_rows(rows, cols, {input_rows_.data() + r0, in, 1, 0}, {weight_.value + c0, out},
                       output.data() + to_size(r0) * to_size(out) + to_size(c0), out, e);
  });
}

void Linear::backward(std::span<const Tensor* const> inputs, const Tensor& output, Tensor& grad_output,
                      std::span<const GradTarget> grad_inputs, ThreadPool& pool) {
  const Tensor& input = *inputs[0];
  const int batch = input.batch();
  const int in = options_.in_features;
  const int out = options_.out_features;
  // dL/dz = dL/dy * relu'(z), with relu'(z) = [y > 0]
  if (options_.activation == Activation::kRelu)
    relu_mask_inplace(pool, output.data(), grad_output.data(), output.size());
  rows_of(input, input_rows_);
  rows_of(grad_output, grad_rows_);

  // dL/dw[k][o] += sum_i x[i][k] * dL/dz[i][o]; the tiles split [in][out], each sums over the whole batch.
  parallel_tiles(pool, in, out, kRows, kColumns, [&](int r0, int rows, int c0, int cols) {
    kernels::gemm_at_b(rows, cols, batch, {input_rows_.data(), r0}, {grad_rows_.data(), c0},
                       weight_.grad + to_size(r0) * to_size(out) + to_size(c0), out, true);
  });
  // dL/db[o] += sum_i dL/dz[i][o]
  parallel_blocks(pool, static_cast<std::size_t>(out), static_cast<std::size_t>(kColumns),
                  [&](std::size_t begin, std::size_t end, int) {
                    for (int i = 0; i < batch; ++i) {
                      for (std::size_t o = begin; o < end; ++o)
                        bias_.grad[o] += grad_rows_[static_cast<std::size_t>(i)][o];
                    }
                  });

  if (grad_inputs.empty() || grad_inputs[0].tensor == nullptr) return;
  Tensor& grad_input = *grad_inputs[0].tensor;
  if (!grad_inputs[0].accumulate) grad_input.resize(batch, input.shape());
  weight_t_.resize(static_cast<std::size_t>(in) * static_cast<std::size_t>(out));
  parallel_blocks(pool, static_cast<std::size_t>(in), 256, [&](std::size_t begin, std::size_t end, int) {
    // rows [begin, end) of w become columns [begin, end) of w^T
    kernels::transpose(weight_.value + begin * static_cast<std::size_t>(out), static_cast<int>(end - begin), out, out,
                       weight_t_.data() + begin, in);
  });
  const kernels::Epilogue epilogue{nullptr, false, grad_inputs[0].accumulate};
  parallel_tiles(pool, batch, in, kRows, kColumns * 2, [&](int r0, int rows, int c0, int cols) {
    // dL/dx[i][k] = sum_o dL/dz[i][o] * w[k][o]
    kernels::gemm_rows(rows, cols, {grad_rows_.data() + r0, out, 1, 0}, {weight_t_.data() + c0, in},
                       grad_input.data() + to_size(r0) * to_size(in) + to_size(c0), in, epilogue);
  });
}

}  // namespace surveyor::nn
