#pragma once
// Gradient checks by central differences, in the manner of tiny-dnn: every (or every k-th) entry of an
// input or parameter is nudged by +-eps, the loss is re-evaluated, and the slope is compared with the
// analytic gradient by relative error |a - n| / max(|a|, |n|, floor). The floor keeps entries whose true
// gradient is ~0 from failing on rounding noise: below it the comparison is effectively absolute.
//
// Tolerance (kGradTolerance = 1e-2): the layers compute in float32 while the loss is summed in double.
// With eps = 1e-3 on O(1) values the float rounding of the forward pass moves the difference quotient by
// up to ~3e-4, well under 1% of the floor (5e-2).
//
// Kinks. A ReLU kink within eps of an entry makes the quotient meaningless (it averages two slopes). A
// wrong gradient is wrong at every scale, a kink's effect vanishes as the step shrinks below its distance,
// so an entry that fails at eps is measured again at eps / 10: if the one-sided slopes agree there (the
// loss is linear at that scale), that finer quotient is the estimate the entry is judged by. Comparing
// the one-sided slopes at eps alone is not enough: one kink on each side can shift both alike (the map
// predictor's whole-model check met this at dec3.bias[0]: slopes -0.9995 / -1.0011 at eps = 1e-3, kinks at
// about +1e-4 and -2.5e-4, slopes -0.9341 / -0.9335 at 1e-4 = the analytic -0.9341). Where the slopes
// disagree at both scales (a kink within eps / 10, or exactly at the entry) and their spread alone can
// explain the error, the entry is counted as `nonsmooth` and left out. In a ReLU network every weight
// feeds dozens of units, so a few percent of entries sit near some kink; checks allow up to 20% and every
// other entry must pass.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <span>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/nn/graph.hpp"
#include "common/nn/rng.hpp"

namespace surveyor::testing {

inline constexpr double kGradTolerance = 1e-2;

struct GradCheckOptions {
  double eps = 1e-3;              // nudge
  double floor = 5e-2;            // denominators never go below this
  std::size_t max_entries = 400;  // check at most this many entries per tensor (evenly spaced)
};

struct GradCheckResult {
  double worst_error = 0.0;
  std::string worst_entry;  // "conv.weight[17]"
  double analytic = 0.0;
  double numeric = 0.0;
  std::size_t checked = 0;
  std::size_t nonsmooth = 0;  // entries skipped because a kink lies within eps

  void merge(const GradCheckResult& other) {
    const std::size_t total = checked + other.checked;
    const std::size_t skipped = nonsmooth + other.nonsmooth;
    if (other.worst_error > worst_error || worst_entry.empty()) *this = other;
    checked = total;
    nonsmooth = skipped;
  }
  [[nodiscard]] bool ok(double tolerance = kGradTolerance) const {
    return worst_error < tolerance && nonsmooth * 5 <= checked;  // at most 20% of entries near a kink
  }
  [[nodiscard]] std::string describe() const {
    return fmt::format(
        "worst relative error {:.3g} at {} (analytic {:.6g}, numeric {:.6g}; {} entries checked, {} near a kink)",
        worst_error, worst_entry, analytic, numeric, checked, nonsmooth);
  }
};

// Compares `analytic` (dL/dvalues) with central differences of `loss` over `values`.
inline GradCheckResult check_gradient(std::span<float> values, std::span<const float> analytic,
                                      const std::function<double()>& loss, const std::string& name,
                                      const GradCheckOptions& options = {}) {
  GradCheckResult result;
  const std::size_t stride = std::max<std::size_t>(1, values.size() / options.max_entries);
  auto relative = [&](double a, double b) {
    return std::abs(a - b) / std::max({std::abs(a), std::abs(b), options.floor});
  };
  const double base = loss();
  for (std::size_t i = 0; i < values.size(); i += stride) {
    const float saved = values[i];
    const double a = analytic[i];
    // The central quotient at step h and the spread of the two one-sided slopes, with the float steps
    // actually taken.
    struct Estimate {
      double central, low, high;
    };
    auto estimate = [&](double h) {
      values[i] = static_cast<float>(saved + h);
      const double h_up = static_cast<double>(values[i]) - saved;
      const double up = loss();
      values[i] = static_cast<float>(saved - h);
      const double h_down = static_cast<double>(saved) - values[i];
      const double down = loss();
      values[i] = saved;
      const double right = (up - base) / h_up;
      const double left = (base - down) / h_down;
      return Estimate{(up - down) / (h_up + h_down), std::min(left, right), std::max(left, right)};
    };
    ++result.checked;
    const Estimate coarse = estimate(options.eps);
    double numeric = coarse.central;
    double error = relative(a, numeric);
    if (error >= kGradTolerance) {
      const Estimate fine = estimate(0.1 * options.eps);
      if (relative(fine.low, fine.high) < kGradTolerance) {  // linear at the finer scale: judge by it
        numeric = fine.central;
        error = relative(a, numeric);
      } else if (std::max(coarse.high, fine.high) - std::min(coarse.low, fine.low) >= std::abs(a - numeric)) {
        ++result.nonsmooth;  // kinked at both scales, and the kinks alone can explain the disagreement
        continue;
      }
    }
    if (error > result.worst_error || result.worst_entry.empty()) {
      result.worst_error = error;
      result.worst_entry = fmt::format("{}[{}]", name, i);
      result.analytic = a;
      result.numeric = numeric;
    }
  }
  return result;
}

// Checks a whole graph: L = sum_i r_i * output_i with fixed random r, against the gradients backward
// gives for every parameter tensor and for the input.
inline GradCheckResult check_graph(nn::Graph& graph, nn::Tensor& input, std::uint64_t seed = 7,
                                   const GradCheckOptions& options = {}) {
  const nn::Tensor& out = graph.forward(input);
  nn::Tensor weights(out.batch(), out.shape());
  nn::Rng rng(seed);
  for (float& w : weights.values()) w = static_cast<float>(rng.uniform() * 2.0 - 1.0);
  auto loss = [&]() {
    const nn::Tensor& y = graph.forward(input);
    double sum = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) sum += static_cast<double>(weights.data()[i]) * y.data()[i];
    return sum;
  };
  graph.forward(input);
  graph.parameters().zero_grads();
  nn::Tensor grad_out = weights;
  nn::Tensor grad_in;
  graph.backward(grad_out, &grad_in);
  // Copies, because the finite differences below run forward passes that reuse the graph's buffers.
  const std::vector<float> input_grad(grad_in.values().begin(), grad_in.values().end());
  const std::vector<float> param_grads(graph.parameters().grads().begin(), graph.parameters().grads().end());

  GradCheckResult result = check_gradient(input.values(), input_grad, loss, "input", options);
  auto& store = graph.parameters();
  for (std::size_t p = 0; p < store.layout().size(); ++p) {
    const auto& info = store.layout()[p];
    result.merge(check_gradient(store.value(static_cast<int>(p)),
                                std::span<const float>(param_grads.data() + info.offset, info.size), loss, info.name,
                                options));
  }
  return result;
}

// Fills a tensor with uniform values in [lo, hi).
inline void fill_uniform(nn::Tensor& t, nn::Rng& rng, float lo = -1.0f, float hi = 1.0f) {
  for (float& v : t.values()) v = lo + (hi - lo) * static_cast<float>(rng.uniform());
}
inline void fill_uniform(std::span<float> values, nn::Rng& rng, float lo = -1.0f, float hi = 1.0f) {
  for (float& v : values) v = lo + (hi - lo) * static_cast<float>(rng.uniform());
}
// Fills every parameter tensor (or, with `grads`, its gradient), leaving the alignment padding zero.
inline void fill_parameters(nn::ParameterStore& store, nn::Rng& rng, float lo = -1.0f, float hi = 1.0f,
                            bool grads = false) {
  for (std::size_t i = 0; i < store.layout().size(); ++i) {
    fill_uniform(grads ? store.grad(static_cast<int>(i)) : store.value(static_cast<int>(i)), rng, lo, hi);
  }
}

}  // namespace surveyor::testing
