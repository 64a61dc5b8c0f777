#include "common/models/actor_critic.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/nn/init/init.hpp"
#include "common/nn/layers/conv2d.hpp"
#include "common/nn/layers/linear.hpp"

namespace surveyor::models {
namespace {

int field(const nlohmann::json& j, const char* name, int lo, int hi) {
  if (!j.contains(name) || !j.at(name).is_number_integer()) {
    throw std::invalid_argument(fmt::format("actor-critic config: '{}' missing or not an integer", name));
  }
  const int v = j.at(name).get<int>();
  if (v < lo || v > hi)
    throw std::invalid_argument(fmt::format("actor-critic config: {} = {} outside [{}, {}]", name, v, lo, hi));
  return v;
}

}  // namespace

nlohmann::json ActorCriticConfig::to_json() const {
  return {{"height", height},           {"width", width},   {"channels", channels},
          {"num_actions", num_actions}, {"hidden", hidden}, {"input_scale", input_scale}};
}

ActorCriticConfig ActorCriticConfig::from_json(const nlohmann::json& j) {
  ActorCriticConfig c;
  c.height = field(j, "height", 36, 4096);
  c.width = field(j, "width", 36, 4096);
  c.channels = field(j, "channels", 1, 64);
  c.num_actions = field(j, "num_actions", 1, 1024);
  c.hidden = field(j, "hidden", 1, 65536);
  if (!j.contains("input_scale") || !j.at("input_scale").is_number()) {
    throw std::invalid_argument("actor-critic config: 'input_scale' missing or not a number");
  }
  c.input_scale = j.at("input_scale").get<float>();
  return c;
}

ActorCritic::ActorCritic(const ActorCriticConfig& config, int threads)
    : config_(config),
      graph_(std::make_unique<nn::Graph>(nn::Shape{config.height, config.width, config.channels}, threads)) {
  using nn::Activation;
  using nn::Conv2d;
  using nn::Graph;
  using nn::Linear;
  if (config.height < 36 || config.width < 36) {
    throw std::invalid_argument(fmt::format(
        "ActorCritic: observation {}x{} smaller than the 36x36 the Nature CNN needs", config.height, config.width));
  }
  Graph& g = *graph_;
  const auto relu = Activation::kRelu;
  conv1_ =
      g.add("conv1",
            Conv2d({.in_channels = config.channels, .out_channels = 32, .kernel = 8, .stride = 4, .activation = relu}),
            {Graph::kInput});
  conv2_ = g.add("conv2", Conv2d({.in_channels = 32, .out_channels = 64, .kernel = 4, .stride = 2, .activation = relu}),
                 {conv1_});
  conv3_ = g.add("conv3", Conv2d({.in_channels = 64, .out_channels = 64, .kernel = 3, .stride = 1, .activation = relu}),
                 {conv2_});
  const int flat = static_cast<int>(g.shape(conv3_).size());
  fc_ = g.add("fc", Linear({.in_features = flat, .out_features = config.hidden, .activation = relu}), {conv3_});
  head_ = g.add("head", Linear({.in_features = config.hidden, .out_features = config.outputs()}), {fc_});
  g.finalize();
}

void ActorCritic::initialize(std::uint64_t seed) {
  nn::Rng rng(seed);
  const double relu_gain = std::sqrt(2.0);
  nn::orthogonal_init(graph_->layer_as<nn::Conv2d>(conv1_), relu_gain, rng);
  nn::orthogonal_init(graph_->layer_as<nn::Conv2d>(conv2_), relu_gain, rng);
  nn::orthogonal_init(graph_->layer_as<nn::Conv2d>(conv3_), relu_gain, rng);
  nn::orthogonal_init(graph_->layer_as<nn::Linear>(fc_), relu_gain, rng);
  // The head is CleanRL's two layers in one: the actor's rows (gain 0.01) and the critic's row (gain 1),
  // each orthogonal on its own. Stored [hidden][outputs], so each output unit is a column.
  auto& head = graph_->layer_as<nn::Linear>(head_);
  const int hidden = config_.hidden;
  const int outputs = config_.outputs();
  std::vector<float> actor(static_cast<std::size_t>(config_.num_actions) * static_cast<std::size_t>(hidden));
  std::vector<float> critic(static_cast<std::size_t>(hidden));
  nn::orthogonal(actor, config_.num_actions, hidden, false, 0.01, rng);
  nn::orthogonal(critic, 1, hidden, false, 1.0, rng);
  for (int k = 0; k < hidden; ++k) {
    const auto row = static_cast<std::size_t>(k) * static_cast<std::size_t>(outputs);
    for (int a = 0; a < config_.num_actions; ++a) {
      head.weight().value[row + static_cast<std::size_t>(a)] = actor[static_cast<std::size_t>(a * hidden + k)];
    }
    head.weight().value[row + static_cast<std::size_t>(config_.num_actions)] = critic[static_cast<std::size_t>(k)];
  }
  std::fill_n(head.bias().value, head.bias().size, 0.0f);
}

const nn::Tensor& ActorCritic::forward(std::span<const std::uint8_t> observations, int batch) {
  return graph_->forward_bytes(observations, batch, graph_->input_shape(), config_.input_scale);
}

const nn::Tensor& ActorCritic::forward(const nn::Tensor& observations) { return graph_->forward(observations); }

void ActorCritic::backward(nn::Tensor& grad_head) { graph_->backward(grad_head); }

nlohmann::json ActorCritic::architecture() const {
  return {{"config", config_.to_json()}, {"graph", graph_->architecture()}};
}

}  // namespace surveyor::models
