#pragma once
// The actor-critic policy as the rollout code uses it: the paper's network (common/models/actor_critic.hpp)
// over uint8 state images, whose outputs are 8 action logits and the value, plus the observation settings
// it was trained with (a checkpoint carries both, so evaluation needs no other flag).
//
// Action prior (optional, `hint_weight` > 0): the caller passes one hint per observation, a move a planner
// would take there (rl::VecEnv computes them with the frontier planner), and the policy's logits become
// network logits + hint_weight at the hinted move. The network then learns a residual on the planner: at
// initialisation (logits near 0) the policy is the planner's move with probability
// e^w / (e^w + 7), and greedy it is the planner; PPO changes it only where deviating pays. kNoHint (no
// planner move, e.g. nothing reachable left) adds nothing. With hint_weight 0 (the paper's policy) hints are
// ignored.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "common/models/actor_critic.hpp"
#include "common/nn/rng.hpp"
#include "common/rl/goal_actions.hpp"
#include "common/rl/vec_env.hpp"
#include "common/sim/observation.hpp"

namespace surveyor::rl {

inline constexpr int kNumActions = 8;                // the simulator's 8 moves
inline constexpr int kNetOutputs = kNumActions + 1;  // the network emits 8 logits, then the value
static_assert(kGoalActions == kNumActions, "goal actions reuse the 8 outputs of the move policy");

class Policy {
 public:
  // The model must take observation.output x observation.output x observation.channels() images and emit 8 logits +
  // value; throws std::invalid_argument otherwise, or for a negative or non-finite hint_weight.
  // `goal_actions`: what the actions mean (moves, or ranked goals: common/rl/goal_actions.hpp), for whoever
  // carries them out (learner::PolicyPlanner); the observation then has the goal channels.
  Policy(std::unique_ptr<models::ActorCritic> model, const sim::ObservationConfig& observation,
         float hint_weight = 0.0F, const GoalActionConfig& goal_actions = {});

  [[nodiscard]] const sim::ObservationConfig& observation() const { return observation_; }
  [[nodiscard]] models::ActorCritic& model() { return *model_; }
  [[nodiscard]] const models::ActorCritic& model() const { return *model_; }
  [[nodiscard]] nn::ParameterStore& parameters() { return model_->parameters(); }
  [[nodiscard]] const nn::ParameterStore& parameters() const { return model_->parameters(); }
  [[nodiscard]] float hint_weight() const { return hint_weight_; }
  [[nodiscard]] bool uses_hints() const { return hint_weight_ > 0.0F; }
  [[nodiscard]] const GoalActionConfig& goal_actions() const { return goal_actions_; }

  // [batch * 9] outputs for `batch` observations of observation().bytes() bytes each, the prior added when
  // the policy uses hints (`hints`: [batch] moves 0..7 or kNoHint; required then, ignored otherwise).
  std::span<const float> forward(std::span<const std::uint8_t> observations, int batch,
                                 std::span<const std::uint8_t> hints = {});
  // Adds the prior to network outputs [batch * 9] in place (the PPO update applies it to its minibatches).
  // Throws std::invalid_argument if the policy uses hints and `hints` is not [batch] of 0..7 / kNoHint.
  void add_prior(std::span<float> outputs, std::span<const std::uint8_t> hints) const;
  // The mean over `hints` of KL(pi || prior), pi = softmax of the logits in `outputs` [batch * 9] (the prior
  // already added) and prior = softmax(hint_weight at the hint), and adds coef * d(mean KL)/d(logits) to
  // `grad` [batch * 9]. Observations without a hint (kNoHint) count 0. A penalty on it keeps the residual
  // where the advantages consistently push it, instead of letting noise walk the rare moves' logits.
  double add_prior_kl(std::span<const float> outputs, std::span<const std::uint8_t> hints, float coef,
                      std::span<float> grad) const;

  // Samples one action per observation; writes actions, their log-probs and the values ([batch] each).
  void act(std::span<const std::uint8_t> observations, int batch, nn::Rng& rng, std::span<int> actions,
           std::span<float> log_probs, std::span<float> values, std::span<const std::uint8_t> hints = {});
  // The most probable action per observation (greedy evaluation).
  void act_greedy(std::span<const std::uint8_t> observations, int batch, std::span<int> actions,
                  std::span<const std::uint8_t> hints = {});
  // Values only (the bootstrap of a rollout; the prior does not touch them).
  void values(std::span<const std::uint8_t> observations, int batch, std::span<float> values);

 private:
  std::span<const float> network_forward(std::span<const std::uint8_t> observations, int batch);

  std::unique_ptr<models::ActorCritic> model_;
  sim::ObservationConfig observation_;
  float hint_weight_ = 0.0F;
  GoalActionConfig goal_actions_;
  std::vector<float> biased_;  // network outputs with the prior added
};

}  // namespace surveyor::rl
