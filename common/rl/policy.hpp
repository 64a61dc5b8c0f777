#pragma once
// The actor-critic policy as the rollout code uses it: the paper's network (common/models/actor_critic.hpp)
// over uint8 state images, whose outputs are 8 action logits and the value, plus the observation settings
// it was trained with (a checkpoint carries both, so evaluation needs no other flag).
#include <cstdint>
#include <memory>
#include <span>

#include "common/models/actor_critic.hpp"
#include "common/nn/rng.hpp"
#include "common/sim/observation.hpp"

namespace surveyor::rl {

inline constexpr int kNumActions = 8;                // the simulator's 8 moves
inline constexpr int kNetOutputs = kNumActions + 1;  // the network emits 8 logits, then the value

class Policy {
 public:
  // The model must take observation.output x observation.output x observation.channels() images and emit 8 logits +
  // value; throws std::invalid_argument otherwise.
  Policy(std::unique_ptr<models::ActorCritic> model, const sim::ObservationConfig& observation);

  [[nodiscard]] const sim::ObservationConfig& observation() const { return observation_; }
  [[nodiscard]] models::ActorCritic& model() { return *model_; }
  [[nodiscard]] const models::ActorCritic& model() const { return *model_; }
  [[nodiscard]] nn::ParameterStore& parameters() { return model_->parameters(); }
  [[nodiscard]] const nn::ParameterStore& parameters() const { return model_->parameters(); }

  // [batch * 9] outputs for `batch` observations of observation().bytes() bytes each.
  std::span<const float> forward(std::span<const std::uint8_t> observations, int batch);

  // Samples one action per observation; writes actions, their log-probs and the values ([batch] each).
  void act(std::span<const std::uint8_t> observations, int batch, nn::Rng& rng, std::span<int> actions,
           std::span<float> log_probs, std::span<float> values);
  // The most probable action per observation (greedy evaluation).
  void act_greedy(std::span<const std::uint8_t> observations, int batch, std::span<int> actions);
  // Values only (the bootstrap of a rollout).
  void values(std::span<const std::uint8_t> observations, int batch, std::span<float> values);

 private:
  std::unique_ptr<models::ActorCritic> model_;
  sim::ObservationConfig observation_;
};

}  // namespace surveyor::rl
