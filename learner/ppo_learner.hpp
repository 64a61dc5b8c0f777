#pragma once
// The PPO update (CleanRL's ppo.py, step for step): GAE on the chunks, then update_epochs passes of
// shuffled minibatches, each a forward, the clipped loss, backward, global-norm clipping and an Adam step.
// It knows nothing of DDS: the local trainer hands it chunks directly, the distributed learner after
// taking them off the wire.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "common/nn/losses/ppo_loss.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/rng.hpp"
#include "common/rl/gae.hpp"
#include "common/rl/policy.hpp"
#include "common/rl/rollout.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::learner {

struct UpdateMetrics {
  nn::PpoLossMetrics loss;          // averaged over the update's minibatches
  double explained_variance = 0.0;  // 1 - Var(R - V) / Var(R) over the batch
  double learning_rate = 0.0;
  double grad_norm = 0.0;  // mean pre-clip global norm
  double prior_kl = 0.0;   // mean KL(pi || frontier prior) of the minibatches (prior_kl_coef > 0 only)
  int minibatches = 0;
  int epochs_run = 0;
  bool abandoned = false;  // `abandon` said stop: nothing of the update was kept (see PpoLearner::update)
};

class PpoLearner {
 public:
  // `policy` is the network being trained (the learner's own copy); must outlive the learner.
  PpoLearner(const PpoConfig& config, rl::Policy& policy, std::uint64_t seed);

  // One PPO update on `chunks` (any number, any T x N each): update number `update` (1-based) of
  // `num_updates`, which anneals the learning rate linearly when anneal_lr (nn::linear_anneal).
  // `abandon`, when given, is asked before every minibatch; once it returns true the update stops and the
  // parameters, the optimiser (moments, step count, rate) and the shuffling RNG are put back as they were
  // before the call, so a learner told to stop mid-update can save the state after the last whole update and
  // exit within one minibatch (an update of a starved host takes minutes), and a resume from that state
  // repeats the abandoned update exactly. The result then has `abandoned` set and no loss figures.
  UpdateMetrics update(std::span<const rl::RolloutChunk> chunks, std::int64_t update, std::int64_t num_updates,
                       const std::function<bool()>& abandon = {});

  // Continues from a checkpoint's optimiser: copies its moments and step count (same parameter layout).
  void restore_optimizer(const nn::Adam& saved);
  [[nodiscard]] nn::Adam& optimizer() { return adam_; }
  [[nodiscard]] const nn::Adam& optimizer() const { return adam_; }
  [[nodiscard]] nn::Rng& rng() { return rng_; }
  [[nodiscard]] const nn::Rng& rng() const { return rng_; }

 private:
  void gather(std::span<const int> indices);

  PpoConfig config_;
  rl::Policy* policy_;
  nn::Adam adam_;
  nn::Rng rng_;  // minibatch shuffling
  // The flattened batch.
  std::vector<std::uint8_t> observations_;
  std::vector<std::uint8_t> actions_, hints_;
  std::vector<float> log_probs_, values_, advantages_, returns_;
  // One minibatch.
  std::vector<std::uint8_t> mb_obs_;
  std::vector<int> mb_actions_;
  std::vector<std::uint8_t> mb_hints_;
  nn::Tensor biased_head_;  // the minibatch's network outputs with the action prior added
  std::vector<float> mb_log_probs_, mb_values_, mb_advantages_, mb_returns_;
  nn::Tensor grad_;
  // The state before an abandonable update, restored if it is abandoned.
  std::vector<float> saved_values_, saved_m_, saved_v_;
};

// Fraction of the variance of `returns` that `values` explain: 1 - Var(R - V) / Var(R) (NaN if Var(R) = 0).
[[nodiscard]] double explained_variance(std::span<const float> values, std::span<const float> returns);

}  // namespace surveyor::learner
