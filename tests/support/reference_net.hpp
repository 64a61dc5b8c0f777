#pragma once
// A double-precision reference forward pass of a Graph, written straight from the layer definitions
// (PyTorch's Conv2d / ConvTranspose2d / Linear semantics, direct loops, no shared code with common/nn) and
// driven by the graph's architecture record. Whole-model gradient checks difference *this* function: in
// double a step of 1e-7 still lies far above rounding, so a ReLU kink inside the step is rare, while in
// float32 (eps ~1e-3) a parameter that feeds hundreds of units has some unit's kink within eps more often
// than not.
//
// Supported kinds: conv2d, conv_transpose2d, linear (on the input flattened in (h, w, c) order), add,
// concat. Weight layouts are those of common/nn (conv [k][k][in][out], transposed conv [in][k][k][out],
// linear [in][out]).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/nn/graph.hpp"
#include "common/nn/rng.hpp"
#include "tests/support/gradcheck.hpp"

namespace surveyor::testing {

// [n][h][w][c] doubles.
struct RefTensor {
  int n = 0, h = 0, w = 0, c = 0;
  std::vector<double> v;

  RefTensor() = default;
  RefTensor(int n_, int h_, int w_, int c_)
      : n(n_), h(h_), w(w_), c(c_), v(static_cast<std::size_t>(n_) * static_cast<std::size_t>(h_ * w_ * c_), 0.0) {}
  [[nodiscard]] std::size_t index(int b, int y, int x, int ch) const {
    return ((static_cast<std::size_t>(b) * static_cast<std::size_t>(h) + static_cast<std::size_t>(y)) *
                static_cast<std::size_t>(w) +
            static_cast<std::size_t>(x)) *
               static_cast<std::size_t>(c) +
           static_cast<std::size_t>(ch);
  }
  double& at(int b, int y, int x, int ch) { return v[index(b, y, x, ch)]; }
  [[nodiscard]] double at(int b, int y, int x, int ch) const { return v[index(b, y, x, ch)]; }
};

// Parameter name ("enc1.weight") -> values, in common/nn's layouts.
using RefParameters = std::map<std::string, std::vector<double>>;

inline RefParameters ref_parameters(const nn::ParameterStore& store) {
  RefParameters out;
  for (std::size_t i = 0; i < store.layout().size(); ++i) {
    const auto values = store.value(static_cast<int>(i));
    out[store.layout()[i].name] = std::vector<double>(values.begin(), values.end());
  }
  return out;
}

inline RefTensor ref_tensor(const nn::Tensor& t) {
  RefTensor r(t.batch(), t.shape().h, t.shape().w, t.shape().c);
  std::copy(t.values().begin(), t.values().end(), r.v.begin());
  return r;
}

namespace detail {

inline double activate(double z, bool relu) { return relu ? std::max(z, 0.0) : z; }

// y[oy][ox][o] = b[o] + sum x[oy*s + ky - p][ox*s + kx - p][i] * w[ky][kx][i][o] over the taps inside x.
inline RefTensor ref_conv2d(const RefTensor& x, const nlohmann::json& cfg, const std::vector<double>& w,
                            const std::vector<double>& b) {
  const int k = cfg.at("kernel"), s = cfg.at("stride"), p = cfg.at("padding"), ci = cfg.at("in_channels"),
            co = cfg.at("out_channels");
  const bool relu = cfg.at("relu");
  RefTensor y(x.n, (x.h + 2 * p - k) / s + 1, (x.w + 2 * p - k) / s + 1, co);
  for (int n = 0; n < y.n; ++n)
    for (int oy = 0; oy < y.h; ++oy)
      for (int ox = 0; ox < y.w; ++ox)
        for (int o = 0; o < co; ++o) {
          double z = b[static_cast<std::size_t>(o)];
          for (int ky = 0; ky < k; ++ky)
            for (int kx = 0; kx < k; ++kx) {
              const int iy = oy * s + ky - p, ix = ox * s + kx - p;
              if (iy < 0 || ix < 0 || iy >= x.h || ix >= x.w) continue;
              for (int i = 0; i < ci; ++i) {
                z += x.at(n, iy, ix, i) * w[static_cast<std::size_t>(((ky * k + kx) * ci + i) * co + o)];
              }
            }
          y.at(n, oy, ox, o) = activate(z, relu);
        }
  return y;
}

// y[oy][ox][o] = b[o] + sum x[iy][ix][i] * w[i][ky][kx][o] over iy*s + ky - p = oy, ix*s + kx - p = ox.
inline RefTensor ref_conv_transpose2d(const RefTensor& x, const nlohmann::json& cfg, const std::vector<double>& w,
                                      const std::vector<double>& b) {
  const int k = cfg.at("kernel"), s = cfg.at("stride"), p = cfg.at("padding"), op = cfg.at("output_padding"),
            ci = cfg.at("in_channels"), co = cfg.at("out_channels");
  const bool relu = cfg.at("relu");
  RefTensor y(x.n, (x.h - 1) * s - 2 * p + k + op, (x.w - 1) * s - 2 * p + k + op, co);
  for (int n = 0; n < y.n; ++n)
    for (int oy = 0; oy < y.h; ++oy)
      for (int ox = 0; ox < y.w; ++ox)
        for (int o = 0; o < co; ++o) {
          double z = b[static_cast<std::size_t>(o)];
          for (int ky = 0; ky < k; ++ky)
            for (int kx = 0; kx < k; ++kx) {
              const int ty = oy + p - ky, tx = ox + p - kx;
              if (ty < 0 || tx < 0 || ty % s != 0 || tx % s != 0 || ty / s >= x.h || tx / s >= x.w) continue;
              for (int i = 0; i < ci; ++i) {
                z += x.at(n, ty / s, tx / s, i) * w[static_cast<std::size_t>(((i * k + ky) * k + kx) * co + o)];
              }
            }
          y.at(n, oy, ox, o) = activate(z, relu);
        }
  return y;
}

// y[o] = b[o] + sum_i x[i] * w[i][o] on each sample flattened in (h, w, c) order.
inline RefTensor ref_linear(const RefTensor& x, const nlohmann::json& cfg, const std::vector<double>& w,
                            const std::vector<double>& b) {
  const int in = cfg.at("in_features"), out = cfg.at("out_features");
  const bool relu = cfg.at("relu");
  if (in != x.h * x.w * x.c) throw std::invalid_argument("ref_linear: input size differs from in_features");
  RefTensor y(x.n, 1, 1, out);
  for (int n = 0; n < x.n; ++n)
    for (int o = 0; o < out; ++o) {
      double z = b[static_cast<std::size_t>(o)];
      for (int i = 0; i < in; ++i) {
        z += x.v[static_cast<std::size_t>(n) * static_cast<std::size_t>(in) + static_cast<std::size_t>(i)] *
             w[static_cast<std::size_t>(i * out + o)];
      }
      y.at(n, 0, 0, o) = activate(z, relu);
    }
  return y;
}

}  // namespace detail

// The output of `graph`'s last node for `input`, in double, with the parameters in `params`.
inline RefTensor ref_forward(const nn::Graph& graph, const RefTensor& input, const RefParameters& params) {
  const nlohmann::json arch = graph.architecture();
  std::map<std::string, RefTensor> outputs{{"input", input}};
  const RefTensor* last = &input;
  for (const auto& node : arch.at("nodes")) {
    const std::string name = node.at("name");
    const std::string kind = node.at("kind");
    const nlohmann::json& cfg = node.at("config");
    const RefTensor& a = outputs.at(node.at("inputs").at(0).get<std::string>());
    RefTensor y;
    if (kind == "add" || kind == "concat") {
      const RefTensor& b = outputs.at(node.at("inputs").at(1).get<std::string>());
      if (kind == "add") {
        y = a;
        for (std::size_t i = 0; i < y.v.size(); ++i) y.v[i] += b.v[i];
      } else {
        y = RefTensor(a.n, a.h, a.w, a.c + b.c);
        for (int n = 0; n < a.n; ++n)
          for (int yy = 0; yy < a.h; ++yy)
            for (int x = 0; x < a.w; ++x)
              for (int ch = 0; ch < y.c; ++ch)
                y.at(n, yy, x, ch) = ch < a.c ? a.at(n, yy, x, ch) : b.at(n, yy, x, ch - a.c);
      }
    } else {
      const std::vector<double>& w = params.at(name + ".weight");
      const std::vector<double>& b = params.at(name + ".bias");
      if (kind == "conv2d") {
        y = detail::ref_conv2d(a, cfg, w, b);
      } else if (kind == "conv_transpose2d") {
        y = detail::ref_conv_transpose2d(a, cfg, w, b);
      } else if (kind == "linear") {
        y = detail::ref_linear(a, cfg, w, b);
      } else {
        throw std::invalid_argument("ref_forward: no reference for layer kind '" + kind + "'");
      }
    }
    last = &(outputs[name] = std::move(y));
  }
  return *last;
}

// Relative tolerance of check_graph_against_reference: the graph's float32 gradient against central
// differences of the double reference. Float rounding over the few hundred terms of a gradient entry
// stays near 1e-4 relative (measured worst 2.4e-4 over 24 seeds and sizes of the map predictor); a wrong
// backward is off by far more.
inline constexpr double kReferenceTolerance = 2e-3;

// Whole-model gradient check: L = sum_i r_i * output_i with fixed random r in [-1, 1). The analytic side is
// graph.backward in float32; the numeric side differences ref_forward with step `h` in double, for every
// entry of every parameter tensor and of the input. An entry whose one-sided slopes differ (a kink within
// h, in practice a unit exactly at zero) is counted as nonsmooth and skipped. The forward itself must match
// the reference to 1e-4 (absolute, plus 1e-4 relative), or the result names "forward" as its worst entry.
inline GradCheckResult check_graph_against_reference(nn::Graph& graph, const nn::Tensor& input, std::uint64_t seed = 7,
                                                     double h = 1e-7) {
  const nn::Tensor& out = graph.forward(input);
  nn::Tensor weights(out.batch(), out.shape());
  nn::Rng rng(seed);
  for (float& w : weights.values()) w = static_cast<float>(rng.uniform() * 2.0 - 1.0);
  RefParameters params = ref_parameters(graph.parameters());
  RefTensor x = ref_tensor(input);
  auto loss = [&]() {
    const RefTensor y = ref_forward(graph, x, params);
    double sum = 0.0;
    for (std::size_t i = 0; i < y.v.size(); ++i) sum += static_cast<double>(weights.data()[i]) * y.v[i];
    return sum;
  };
  GradCheckResult result;
  {
    const RefTensor y = ref_forward(graph, x, params);
    for (std::size_t i = 0; i < y.v.size(); ++i) {
      const double diff = std::abs(y.v[i] - static_cast<double>(out.data()[i]));
      if (diff > 1e-4 * (1.0 + std::abs(y.v[i])) && diff > result.worst_error) {
        result.worst_error = diff;
        result.worst_entry = fmt::format("forward[{}]", i);
        result.analytic = out.data()[i];
        result.numeric = y.v[i];
      }
    }
    if (!result.worst_entry.empty()) {
      result.worst_error = 1.0;  // any forward mismatch fails the check
      return result;
    }
  }
  graph.parameters().zero_grads();
  nn::Tensor grad_out = weights;
  nn::Tensor grad_in;
  graph.backward(grad_out, &grad_in);
  const double base = loss();
  auto check = [&](std::vector<double>& values, std::span<const float> analytic, const std::string& name) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double saved = values[i];
      values[i] = saved + h;
      const double up = loss();
      values[i] = saved - h;
      const double down = loss();
      values[i] = saved;
      ++result.checked;
      const double right = (up - base) / h;
      const double left = (base - down) / h;
      if (std::abs(right - left) > 1e-6 * std::max(1.0, std::abs(right))) {
        ++result.nonsmooth;
        continue;
      }
      const double numeric = (up - down) / (2.0 * h);
      const double a = analytic[i];
      const double error = std::abs(a - numeric) / std::max({std::abs(a), std::abs(numeric), 1e-2});
      if (error > result.worst_error || result.worst_entry.empty()) {
        result.worst_error = error;
        result.worst_entry = fmt::format("{}[{}]", name, i);
        result.analytic = a;
        result.numeric = numeric;
      }
    }
  };
  check(x.v, grad_in.values(), "input");
  const nn::ParameterStore& store = graph.parameters();
  for (std::size_t p = 0; p < store.layout().size(); ++p) {
    const nn::ParameterInfo& info = store.layout()[p];
    check(params.at(info.name), store.grad(static_cast<int>(p)), info.name);
  }
  return result;
}

}  // namespace surveyor::testing
