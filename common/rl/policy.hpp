#pragma once
// The actor-critic policy as the rollout code uses it: a network over uint8 state images whose 9 outputs
// are 8 action logits and the value, plus the observation settings it was trained with (a checkpoint
// carries both, so evaluation needs no other flag).
#include <cstdint>
#include <memory>
#include <span>

#include "common/nn/graph.hpp"
#include "common/nn/rng.hpp"
#include "common/rl/categorical.hpp"
#include "common/sim/observation.hpp"

namespace surveyor::rl {

class Policy {
 public:
  // `graph` maps [B][output][output][1] images (bytes * input_scale) to [B][1][1][9].
  Policy(std::unique_ptr<nn::Graph> graph, const sim::ObservationConfig& observation, float input_scale);

  [[nodiscard]] const sim::ObservationConfig& observation() const { return observation_; }
  [[nodiscard]] float input_scale() const { return input_scale_; }
  [[nodiscard]] nn::Graph& graph() { return *graph_; }
  [[nodiscard]] const nn::Graph& graph() const { return *graph_; }

  // [batch * 9] outputs for `batch` observations of observation().pixels() bytes each.
  std::span<const float> forward(std::span<const std::uint8_t> observations, int batch);

  // Samples one action per observation; writes actions, their log-probs and the values ([batch] each).
  void act(std::span<const std::uint8_t> observations, int batch, nn::Rng& rng, std::span<int> actions,
           std::span<float> log_probs, std::span<float> values);
  // Values only (the bootstrap of a rollout).
  void values(std::span<const std::uint8_t> observations, int batch, std::span<float> values);

 private:
  std::unique_ptr<nn::Graph> graph_;
  sim::ObservationConfig observation_;
  float input_scale_;
};

}  // namespace surveyor::rl
