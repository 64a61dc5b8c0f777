#include "learner/actor_critic.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/QR>
#include <fmt/format.h>

#include "common/nn/layers/conv2d.hpp"
#include "common/nn/layers/flatten.hpp"
#include "common/nn/layers/linear.hpp"
#include "common/nn/rng.hpp"
#include "common/rl/categorical.hpp"

namespace surveyor::learner {
namespace {

// Fills `w` ([rows][cols] row-major, rows = fan_in, cols = fan_out) with a (semi-)orthogonal matrix
// times `gain`, from the QR decomposition of a Gaussian matrix as torch.nn.init.orthogonal_ does.
void orthogonal(float* w, int rows, int cols, double gain, nn::Rng& rng) {
  const int big = std::max(rows, cols);
  const int small = std::min(rows, cols);
  Eigen::MatrixXd a(big, small);
  for (int i = 0; i < big; ++i) {
    for (int j = 0; j < small; ++j) a(i, j) = rng.normal();
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(big, small);
  // Sign correction makes the distribution uniform over orthogonal matrices.
  const Eigen::MatrixXd r = qr.matrixQR().topLeftCorner(small, small);
  for (int j = 0; j < small; ++j) {
    if (r(j, j) < 0) q.col(j) *= -1.0;
  }
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double v = rows >= cols ? q(i, j) : q(j, i);
      w[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(j)] = static_cast<float>(gain * v);
    }
  }
}

int conv_out(int in, int kernel, int stride) { return (in - kernel) / stride + 1; }

}  // namespace

std::unique_ptr<nn::Graph> make_actor_critic(int side, int threads, std::uint64_t seed) {
  const int s1 = conv_out(side, 8, 4);
  const int s2 = s1 > 0 ? conv_out(s1, 4, 2) : 0;
  const int s3 = s2 > 0 ? conv_out(s2, 3, 1) : 0;
  if (s3 < 1) throw std::invalid_argument(fmt::format("make_actor_critic: a {}x{} image is too small for the Nature CNN (need >= 36)", side, side));
  auto g = std::make_unique<nn::Graph>(nn::Shape{side, side, 1}, threads);
  int x = g->add("conv1", nn::Conv2d({1, 32, 8, 4, 0, nn::Activation::kRelu}), {nn::Graph::kInput});
  x = g->add("conv2", nn::Conv2d({32, 64, 4, 2, 0, nn::Activation::kRelu}), {x});
  x = g->add("conv3", nn::Conv2d({64, 64, 3, 1, 0, nn::Activation::kRelu}), {x});
  x = g->add("flatten", nn::Flatten(), {x});
  x = g->add("fc", nn::Linear({s3 * s3 * 64, 512, nn::Activation::kRelu}), {x});
  g->add("head", nn::Linear({512, rl::kNetOutputs, nn::Activation::kNone}), {x});
  g->finalize();

  nn::Rng rng(seed);
  const double hidden = std::sqrt(2.0);
  auto init = [&](const char* node, double gain, int fan_in) {
    nn::ParameterStore& p = g->parameters();
    const int w = p.find(std::string(node) + ".weight");
    const auto values = p.value(w);
    const int fan_out = static_cast<int>(values.size()) / fan_in;
    orthogonal(values.data(), fan_in, fan_out, gain, rng);
  };
  init("conv1", hidden, 8 * 8 * 1);
  init("conv2", hidden, 4 * 4 * 32);
  init("conv3", hidden, 3 * 3 * 64);
  init("fc", hidden, s3 * s3 * 64);
  // The head's columns: 8 logits (gain 0.01) then the value (gain 1), each orthogonal on its own.
  {
    nn::ParameterStore& p = g->parameters();
    const auto w = p.value(p.find("head.weight"));  // [512][9]
    std::vector<float> logits(512 * rl::kNumActions), value(512);
    orthogonal(logits.data(), 512, rl::kNumActions, 0.01, rng);
    orthogonal(value.data(), 512, 1, 1.0, rng);
    for (int i = 0; i < 512; ++i) {
      for (int j = 0; j < rl::kNumActions; ++j) w[static_cast<std::size_t>(i * rl::kNetOutputs + j)] = logits[static_cast<std::size_t>(i * rl::kNumActions + j)];
      w[static_cast<std::size_t>(i * rl::kNetOutputs + rl::kNumActions)] = value[static_cast<std::size_t>(i)];
    }
  }
  return g;
}

}  // namespace surveyor::learner
