#include "common/models/actor_critic.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "common/models/model_io.hpp"
#include "common/nn/losses/ppo_loss.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/optim/grad_clip.hpp"
#include "tests/support/gradcheck.hpp"

namespace surveyor::models {
namespace {

std::vector<std::uint8_t> random_observations(int batch, const ActorCriticConfig& c, std::uint64_t seed) {
  nn::Rng rng(seed);
  const std::uint8_t palette[4] = {0, 15, 30, 255};
  std::vector<std::uint8_t> obs(static_cast<std::size_t>(batch * c.height * c.width * c.channels));
  for (auto& v : obs) v = palette[rng.next() % 4];
  return obs;
}

bool bit_equal(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

TEST(ActorCritic, BuildsTheNatureCnnForAnyObservationSize) {
  struct Case {
    int h, w;
    int conv3_h, conv3_w;
  };
  // 64: 15 -> 6 -> 4; 84: 20 -> 9 -> 7; 48 x 100: (11, 24) -> (4, 11) -> (2, 9)
  for (const Case c : {Case{64, 64, 4, 4}, Case{84, 84, 7, 7}, Case{48, 100, 2, 9}}) {
    ActorCritic net({.height = c.h, .width = c.w});
    EXPECT_EQ(net.graph().shape(3), (nn::Shape{c.conv3_h, c.conv3_w, 64}));
    EXPECT_EQ(net.graph().output_shape(), (nn::Shape{1, 1, 9}));
    const std::size_t expected = (8 * 8 * 32 + 32) + (4 * 4 * 32 * 64 + 64) + (3 * 3 * 64 * 64 + 64) +
                                 (static_cast<std::size_t>(c.conv3_h * c.conv3_w * 64) * 512 + 512) + (512 * 9 + 9);
    EXPECT_EQ(net.parameters().parameter_count(), expected) << c.h << "x" << c.w;
  }
  EXPECT_THROW(ActorCritic({.height = 35, .width = 64}), std::invalid_argument);
}

TEST(ActorCritic, OrthogonalInitIsSeededWithSmallLogitsAndAUnitScaleValue) {
  ActorCritic a({}), b({});
  a.initialize(5);
  b.initialize(5);
  EXPECT_TRUE(bit_equal(a.parameters().values(), b.parameters().values()));
  const auto obs = random_observations(64, a.config(), 1);
  const nn::Tensor& head = a.forward(obs, 64);
  double logit_sq = 0.0, value_sq = 0.0;
  for (int i = 0; i < 64; ++i) {
    for (int k = 0; k < 8; ++k) logit_sq += std::pow(head.sample(i)[k], 2);
    value_sq += std::pow(head.sample(i)[8], 2);
  }
  // gain 0.01 vs 1 on the same 512 features: logits are ~100x smaller than the value
  EXPECT_LT(std::sqrt(logit_sq / (64 * 8)) * 20, std::sqrt(value_sq / 64));
}

TEST(ActorCritic, ByteObservationsEqualScaledFloatOnes) {
  ActorCritic net({});
  net.initialize(1);
  const auto obs = random_observations(3, net.config(), 2);
  const auto bytes_out = net.forward(obs, 3).values();
  const std::vector<float> from_bytes(bytes_out.begin(), bytes_out.end());
  nn::Tensor x(3, {64, 64, 1});
  for (std::size_t i = 0; i < obs.size(); ++i) x.data()[i] = static_cast<float>(obs[i]) * (1.0f / 255.0f);
  EXPECT_TRUE(bit_equal(from_bytes, net.forward(x).values()));
}

TEST(ActorCritic, ASampleGetsTheSameOutputAloneAsInABatch) {
  ActorCritic net({});
  net.initialize(2);
  const auto obs = random_observations(16, net.config(), 3);
  const auto batch_out = net.forward(obs, 16).values();
  const std::vector<float> batched(batch_out.begin(), batch_out.end());
  const std::size_t per = 64 * 64;
  for (int i = 0; i < 16; i += 5) {
    const nn::Tensor& one = net.forward(std::span(obs).subspan(static_cast<std::size_t>(i) * per, per), 1);
    EXPECT_TRUE(bit_equal(one.values(), std::span(batched).subspan(static_cast<std::size_t>(i) * 9, 9)))
        << "sample " << i;
  }
}

TEST(ActorCritic, WholeModelGradientsMatchFiniteDifferences) {
  ActorCritic net({.height = 36, .width = 40, .channels = 2, .hidden = 24});
  net.initialize(3);
  nn::Tensor x(2, {36, 40, 2});
  nn::Rng rng(4);
  testing::fill_uniform(x, rng, 0.0f, 1.0f);
  testing::GradCheckOptions options;
  options.max_entries = 60;
  const auto result = testing::check_graph(net.graph(), x, 7, options);
  EXPECT_TRUE(result.ok()) << result.describe();
}

// One PPO-style training step: forward, loss, backward, clip, Adam.
std::vector<float> train_steps(int threads, int steps) {
  ActorCritic net({}, threads);
  net.initialize(11);
  nn::Adam adam(net.parameters(), {.lr = 1e-3f});
  const int batch = 32;
  const auto obs = random_observations(batch, net.config(), 12);
  nn::Rng rng(13);
  std::vector<int> actions(batch);
  std::vector<float> old_lp(batch, std::log(0.125f)), adv(batch), ret(batch), old_v(batch, 0.0f);
  for (int i = 0; i < batch; ++i) {
    actions[static_cast<std::size_t>(i)] = static_cast<int>(rng.next() % 8);
    adv[static_cast<std::size_t>(i)] = static_cast<float>(rng.normal());
    ret[static_cast<std::size_t>(i)] = static_cast<float>(rng.normal());
  }
  nn::Tensor grad;
  for (int s = 0; s < steps; ++s) {
    const nn::Tensor& head = net.forward(obs, batch);
    nn::ppo_loss(head, {actions, old_lp, adv, ret, old_v}, {}, grad);
    net.parameters().zero_grads();
    net.backward(grad);
    nn::clip_grad_norm(net.parameters().grads(), 0.5, &net.graph().pool());
    adam.step(net.parameters(), &net.graph().pool());
  }
  return {net.parameters().values().begin(), net.parameters().values().end()};
}

TEST(ActorCritic, TrainingIsBitIdenticalWhenRepeatedAndAcrossThreadCounts) {
  const auto one = train_steps(1, 3);
  EXPECT_TRUE(bit_equal(one, train_steps(1, 3)));
  EXPECT_TRUE(bit_equal(one, train_steps(2, 3)));  // task boundaries never depend on the thread count
}

TEST(ActorCritic, CheckpointRoundTripRebuildsTheModelAndItsOptimiser) {
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("surveyor_ac_{}", ::getpid());
  std::filesystem::create_directories(dir);
  ActorCritic net({.height = 84, .width = 84});
  net.initialize(21);
  nn::Adam adam(net.parameters(), {.lr = 3e-4f});
  nn::Rng rng(1);
  testing::fill_parameters(net.parameters(), rng, -1e-3f, 1e-3f, true);
  adam.step(net.parameters());
  save_model(dir / "ac.safetensors", net, &adam, {{"ppo.config", R"({"clip_coef": 0.2})"}});
  const auto loaded = load_actor_critic(dir / "ac.safetensors", 2);
  EXPECT_EQ(loaded.model->config().height, 84);
  EXPECT_EQ(loaded.model->threads(), 2);
  EXPECT_TRUE(bit_equal(loaded.model->parameters().values(), net.parameters().values()));
  ASSERT_NE(loaded.optimizer, nullptr);
  EXPECT_EQ(loaded.optimizer->steps(), 1);
  EXPECT_FLOAT_EQ(loaded.optimizer->lr(), 3e-4f);
  EXPECT_TRUE(bit_equal(loaded.optimizer->v(), adam.v()));
  EXPECT_EQ(loaded.metadata.at("ppo.config"), R"({"clip_coef": 0.2})");
  EXPECT_THROW((void)load_map_predictor(dir / "ac.safetensors"), std::runtime_error);  // wrong kind
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace surveyor::models
