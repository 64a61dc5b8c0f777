#include "common/nn/init/init.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/common/nn/layer_testing.hpp"

namespace surveyor::nn {
namespace {

// Max |(W W^T)_{ij} - gain^2 [i == j]| over the rows of a row-major rows x cols matrix.
double row_orthogonality_error(const std::vector<float>& w, int rows, int cols, double gain) {
  double worst = 0.0;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < rows; ++j) {
      double dot = 0.0;
      for (int c = 0; c < cols; ++c) dot += static_cast<double>(w[to_size(i * cols + c)]) * w[to_size(j * cols + c)];
      worst = std::max(worst, std::abs(dot - (i == j ? gain * gain : 0.0)));
    }
  return worst;
}

TEST(Init, OrthogonalWideMatrixHasOrthonormalRowsTimesGain) {
  Rng rng(1);
  std::vector<float> w(8 * 30);
  orthogonal(w, 8, 30, false, 2.0, rng);
  EXPECT_LT(row_orthogonality_error(w, 8, 30, 2.0), 1e-5);
}

TEST(Init, OrthogonalTallMatrixHasOrthonormalColumns) {
  Rng rng(2);
  std::vector<float> w(30 * 8), wt(8 * 30);
  orthogonal(w, 30, 8, false, 1.0, rng);
  for (int r = 0; r < 30; ++r)
    for (int c = 0; c < 8; ++c) wt[to_size(c * 30 + r)] = w[to_size(r * 8 + c)];
  EXPECT_LT(row_orthogonality_error(wt, 8, 30, 1.0), 1e-5);
}

TEST(Init, OrthogonalConvInitIsSeededAndZeroesTheBias) {
  auto a = single_layer({9, 9, 2}, Conv2d({.in_channels = 2, .out_channels = 4, .kernel = 3}));
  auto b = single_layer({9, 9, 2}, Conv2d({.in_channels = 2, .out_channels = 4, .kernel = 3}), 99);
  Rng ra(7), rb(7);
  orthogonal_init(a->layer_as<Conv2d>(1), std::sqrt(2.0), ra);
  orthogonal_init(b->layer_as<Conv2d>(1), std::sqrt(2.0), rb);
  const auto& wa = a->parameters().values();
  const auto& wb = b->parameters().values();
  EXPECT_TRUE(std::equal(wa.begin(), wa.end(), wb.begin()));
  const auto bias = a->layer_as<Conv2d>(1).bias();
  for (std::size_t i = 0; i < bias.size; ++i) EXPECT_EQ(bias.value[i], 0.0f);
  // stored [K][out]: the rows of its transpose (one per output channel) are orthogonal with norm^2 = 2
  const auto weight = a->layer_as<Conv2d>(1).weight();
  std::vector<float> rows(weight.size);
  for (int k = 0; k < 18; ++k)
    for (int o = 0; o < 4; ++o) rows[to_size(o * 18 + k)] = weight.value[k * 4 + o];
  EXPECT_LT(row_orthogonality_error(rows, 4, 18, std::sqrt(2.0)), 1e-5);
}

TEST(Init, KaimingNormalHasStdGainOverRootFanIn) {
  auto g = single_layer({1, 1, 200}, Linear({.in_features = 200, .out_features = 300}));
  Rng rng(3);
  kaiming_normal_init(g->layer_as<Linear>(1), rng);
  const auto w = g->layer_as<Linear>(1).weight();
  double sum = 0.0, sq = 0.0;
  for (std::size_t i = 0; i < w.size; ++i) {
    sum += w.value[i];
    sq += static_cast<double>(w.value[i]) * w.value[i];
  }
  const double n = static_cast<double>(w.size);
  EXPECT_NEAR(sum / n, 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(sq / n), std::sqrt(2.0 / 200.0), 0.002);
}

}  // namespace
}  // namespace surveyor::nn
