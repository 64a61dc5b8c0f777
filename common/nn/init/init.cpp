// GCC 12 warns -Wmaybe-uninitialized inside its AVX-512 headers once Eigen's packets are inlined
// (GCC bug 105593, fixed in GCC 13). Silenced for this file only, before any header is read.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ == 12
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "common/nn/init/init.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/QR>

namespace surveyor::nn {
namespace {

void zero(const ParameterSlot& slot) { std::fill_n(slot.value, slot.size, 0.0f); }

void normal_fill(const ParameterSlot& slot, double std_dev, Rng& rng) {
  for (std::size_t i = 0; i < slot.size; ++i) slot.value[i] = static_cast<float>(std_dev * rng.normal());
}

}  // namespace

void orthogonal(std::span<float> w, int rows, int cols, bool transposed_storage, double gain, Rng& rng) {
  if (rows < 1 || cols < 1 || w.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols)) {
    throw std::invalid_argument(fmt::format("orthogonal: {} values for a {} x {} matrix", w.size(), rows, cols));
  }
  // As torch.nn.init.orthogonal_: QR of a Gaussian matrix with at least as many rows as columns, column
  // signs fixed by diag(R) so the result is uniformly distributed, transposed back if it was wide.
  const bool wide = rows < cols;
  const int tall_rows = wide ? cols : rows;
  const int tall_cols = wide ? rows : cols;
  Eigen::MatrixXd gaussian(tall_rows, tall_cols);
  for (int r = 0; r < tall_rows; ++r)
    for (int c = 0; c < tall_cols; ++c) gaussian(r, c) = rng.normal();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(gaussian);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(tall_rows, tall_cols);
  for (int c = 0; c < tall_cols; ++c) {
    if (qr.matrixQR()(c, c) < 0.0) q.col(c) *= -1.0;
  }
  const Eigen::MatrixXd m = wide ? Eigen::MatrixXd(q.transpose()) : q;  // rows x cols
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t index =
          transposed_storage ? to_size(c) * to_size(rows) + to_size(r) : to_size(r) * to_size(cols) + to_size(c);
      w[index] = static_cast<float>(gain * m(r, c));
    }
  }
}

void orthogonal_init(Conv2d& layer, double gain, Rng& rng) {
  // stored [K][out]: the transpose of the [out][K] matrix whose rows are the output units
  orthogonal({layer.weight().value, layer.weight().size}, layer.options().out_channels, layer.patch_size(), true, gain,
             rng);
  zero(layer.bias());
}

void orthogonal_init(Linear& layer, double gain, Rng& rng) {
  orthogonal({layer.weight().value, layer.weight().size}, layer.options().out_features, layer.options().in_features,
             true, gain, rng);
  zero(layer.bias());
}

void orthogonal_init(ConvTranspose2d& layer, double gain, Rng& rng) {
  // PyTorch views a transposed-conv weight [in][out][k][k] with rows = in; ours is [in][k][k][out]
  orthogonal({layer.weight().value, layer.weight().size}, layer.options().in_channels, layer.patch_size(), false, gain,
             rng);
  zero(layer.bias());
}

void kaiming_normal_init(Conv2d& layer, Rng& rng, double gain) {
  normal_fill(layer.weight(), gain / std::sqrt(static_cast<double>(layer.patch_size())), rng);
  zero(layer.bias());
}

void kaiming_normal_init(Linear& layer, Rng& rng, double gain) {
  normal_fill(layer.weight(), gain / std::sqrt(static_cast<double>(layer.options().in_features)), rng);
  zero(layer.bias());
}

void kaiming_normal_init(ConvTranspose2d& layer, Rng& rng, double gain) {
  const auto& o = layer.options();
  const double fan_in = std::max(1.0, static_cast<double>(o.kernel * o.kernel * o.in_channels) / (o.stride * o.stride));
  normal_fill(layer.weight(), gain / std::sqrt(fan_in), rng);
  zero(layer.bias());
}

}  // namespace surveyor::nn
