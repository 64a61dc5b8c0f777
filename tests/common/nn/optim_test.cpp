#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/nn/optim/adam.hpp"
#include "common/nn/optim/grad_clip.hpp"
#include "common/nn/optim/schedule.hpp"
#include "common/nn/rng.hpp"

namespace surveyor::nn {
namespace {

TEST(Adam, MatchesTheBiasCorrectedUpdateComputedInDouble) {
  const AdamConfig config{.lr = 0.01f, .beta1 = 0.9f, .beta2 = 0.999f, .eps = 1e-5f};
  std::vector<float> p{0.5f, -1.0f, 2.0f};
  std::vector<double> pd(p.begin(), p.end()), md(3, 0.0), vd(3, 0.0);
  Adam adam(3, config);
  const double grads[3][3] = {{0.1, -0.2, 0.0}, {0.3, 0.1, -1.0}, {-0.2, 0.0, 0.5}};
  for (int t = 1; t <= 3; ++t) {
    std::vector<float> g(grads[t - 1], grads[t - 1] + 3);
    adam.step(p, g);
    for (std::size_t i = 0; i < 3; ++i) {
      md[i] = 0.9 * md[i] + 0.1 * g[i];
      vd[i] = 0.999 * vd[i] + 0.001 * g[i] * g[i];
      const double m_hat = md[i] / (1 - std::pow(0.9, t));
      const double v_hat = vd[i] / (1 - std::pow(0.999, t));
      pd[i] -= 0.01 * m_hat / (std::sqrt(v_hat) + 1e-5);
      EXPECT_NEAR(p[i], pd[i], 1e-6) << "step " << t << " entry " << i;
    }
  }
  EXPECT_EQ(adam.steps(), 3);
  // The first step moves each parameter by about lr in the direction against its gradient.
  Adam fresh(1, config);
  std::vector<float> q{0.0f};
  const std::vector<float> g{4.0f};
  fresh.step(q, g);
  EXPECT_NEAR(q[0], -0.01f, 1e-6);
}

TEST(Adam, ThreadedStepIsBitIdenticalToTheSerialOne) {
  Rng rng(1);
  const std::size_t n = 300000;
  std::vector<float> p(n), g(n);
  for (std::size_t i = 0; i < n; ++i) {
    p[i] = static_cast<float>(rng.normal());
    g[i] = static_cast<float>(rng.normal());
  }
  std::vector<float> q = p;
  Adam serial(n), threaded(n);
  ThreadPool pool(2);
  for (int t = 0; t < 3; ++t) {
    serial.step(p, g);
    threaded.step(q, g, &pool);
  }
  EXPECT_EQ(p, q);
}

TEST(GradClip, ScalesToTheMaximumNormOnlyWhenAbove) {
  std::vector<float> g{3.0f, 4.0f};  // norm 5
  EXPECT_NEAR(clip_grad_norm(g, 10.0), 5.0, 1e-9);
  EXPECT_EQ(g[0], 3.0f);
  EXPECT_NEAR(clip_grad_norm(g, 0.5), 5.0, 1e-9);
  EXPECT_NEAR(std::hypot(g[0], g[1]), 0.5, 1e-6);
  EXPECT_NEAR(g[0] / g[1], 0.75, 1e-6);  // direction kept
  std::vector<float> big(200000, 1.0f);
  ThreadPool pool(2);
  EXPECT_EQ(global_norm(big), global_norm(big, &pool));
  EXPECT_NEAR(global_norm(big), std::sqrt(200000.0), 1e-6);
}

TEST(Schedule, LinearAnnealingFollowsCleanRl) {
  EXPECT_FLOAT_EQ(linear_anneal(2.5e-4f, 1, 100), 2.5e-4f);  // first update: full rate
  EXPECT_FLOAT_EQ(linear_anneal(2.5e-4f, 51, 100), 1.25e-4f);
  EXPECT_FLOAT_EQ(linear_anneal(2.5e-4f, 100, 100), 2.5e-6f);  // last update: lr0 / num_updates
}

}  // namespace
}  // namespace surveyor::nn
