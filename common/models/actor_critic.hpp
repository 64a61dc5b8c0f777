#pragma once
// The paper's actor-critic: the Nature-DQN CNN (Mnih et al. 2015) with one output layer of 9 units, the
// 8 action logits and the state value (the paper: "the networks of the value function and the policy
// distribution are the same").
//
//   observation [h][w][c] uint8, times input_scale
//   conv1  32 filters 8x8 stride 4, ReLU
//   conv2  64 filters 4x4 stride 2, ReLU
//   conv3  64 filters 3x3 stride 1, ReLU
//   fc     512 units, ReLU (on conv3's output flattened in (h, w, c) order)
//   head   num_actions logits, then 1 value
//
// Any observation size from 36 x 36 up works (64 x 64 and 84 x 84 are the usual ones). Initialisation
// follows CleanRL's PPO: orthogonal, gain sqrt(2) for the hidden layers, 0.01 for the logits, 1 for the
// value, zero biases.
#include <cstdint>
#include <memory>
#include <span>

#include <nlohmann/json_fwd.hpp>

#include "common/nn/graph.hpp"

namespace surveyor::models {

struct ActorCriticConfig {
  int height = 64;                    // observation rows
  int width = 64;                     // observation columns
  int channels = 1;                   // observation channels (the paper: 1)
  int num_actions = 8;                // the paper's 8 moves
  int hidden = 512;                   // units of the fully connected layer
  float input_scale = 1.0f / 255.0f;  // observation bytes are multiplied by this

  [[nodiscard]] int outputs() const { return num_actions + 1; }
  [[nodiscard]] nlohmann::json to_json() const;
  // Throws std::invalid_argument naming the field that is missing or out of range.
  [[nodiscard]] static ActorCriticConfig from_json(const nlohmann::json& j);
};

class ActorCritic {
 public:
  // Builds the network (parameters zero until initialize()). Throws std::invalid_argument if the
  // observation is too small for the three convolutions.
  explicit ActorCritic(const ActorCriticConfig& config, int threads = 1);

  // CleanRL's orthogonal initialisation from a seed: same seed, same weights.
  void initialize(std::uint64_t seed);

  // Head output [batch][num_actions + 1] for `batch` observations [batch][h][w][c] of raw bytes.
  const nn::Tensor& forward(std::span<const std::uint8_t> observations, int batch);
  // The same for observations already in float (and already scaled).
  const nn::Tensor& forward(const nn::Tensor& observations);
  // Back-propagates dL/d(head) (overwritten) through the latest forward, adding to parameters().grads().
  void backward(nn::Tensor& grad_head);

  [[nodiscard]] const ActorCriticConfig& config() const { return config_; }
  [[nodiscard]] nn::Graph& graph() { return *graph_; }
  [[nodiscard]] nn::ParameterStore& parameters() { return graph_->parameters(); }
  [[nodiscard]] const nn::ParameterStore& parameters() const { return graph_->parameters(); }
  void set_threads(int threads) { graph_->set_threads(threads); }
  [[nodiscard]] int threads() const { return graph_->threads(); }
  // {"config": ..., "graph": ...}: what a checkpoint records.
  [[nodiscard]] nlohmann::json architecture() const;

 private:
  ActorCriticConfig config_;
  std::unique_ptr<nn::Graph> graph_;
  int conv1_ = 0, conv2_ = 0, conv3_ = 0, fc_ = 0, head_ = 0;  // node ids
};

}  // namespace surveyor::models
