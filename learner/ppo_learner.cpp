#include "learner/ppo_learner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "common/nn/optim/grad_clip.hpp"
#include "common/nn/optim/schedule.hpp"

namespace surveyor::learner {

double explained_variance(std::span<const float> values, std::span<const float> returns) {
  const auto n = static_cast<double>(returns.size());
  double mean_r = 0.0, mean_d = 0.0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    mean_r += returns[i];
    mean_d += returns[i] - values[i];
  }
  mean_r /= n;
  mean_d /= n;
  double var_r = 0.0, var_d = 0.0;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    var_r += (returns[i] - mean_r) * (returns[i] - mean_r);
    const double d = returns[i] - values[i] - mean_d;
    var_d += d * d;
  }
  return var_r == 0.0 ? std::nan("") : 1.0 - var_d / var_r;
}

PpoLearner::PpoLearner(const PpoConfig& config, rl::Policy& policy, std::uint64_t seed)
    : config_(config),
      policy_(&policy),
      adam_(policy.parameters(), nn::AdamConfig{.lr = static_cast<float>(config.learning_rate)}),
      rng_(seed ^ 0x5EEDF00DULL) {
  validate(config_);
}

void PpoLearner::restore_optimizer(const nn::Adam& saved) {
  if (saved.size() != adam_.size()) {
    throw std::invalid_argument(
        fmt::format("PpoLearner: saved optimiser holds {} values, the policy has {}", saved.size(), adam_.size()));
  }
  std::copy(saved.m().begin(), saved.m().end(), adam_.m().begin());
  std::copy(saved.v().begin(), saved.v().end(), adam_.v().begin());
  adam_.set_steps(saved.steps());
}

void PpoLearner::gather(std::span<const int> indices) {
  const std::size_t obs_bytes = static_cast<std::size_t>(policy_->observation().bytes());
  const std::size_t n = indices.size();
  mb_obs_.resize(n * obs_bytes);
  mb_actions_.resize(n);
  mb_hints_.resize(hints_.empty() ? 0 : n);
  mb_log_probs_.resize(n);
  mb_values_.resize(n);
  mb_advantages_.resize(n);
  mb_returns_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(indices[k]);
    std::memcpy(mb_obs_.data() + k * obs_bytes, observations_.data() + i * obs_bytes, obs_bytes);
    mb_actions_[k] = actions_[i];  // uint8 on the wire, int for the loss
    if (!hints_.empty()) mb_hints_[k] = hints_[i];
    mb_log_probs_[k] = log_probs_[i];
    mb_values_[k] = values_[i];
    mb_advantages_[k] = advantages_[i];
    mb_returns_[k] = returns_[i];
  }
}

UpdateMetrics PpoLearner::update(std::span<const rl::RolloutChunk> chunks, std::int64_t update,
                                 std::int64_t num_updates, const std::function<bool()>& abandon) {
  const std::size_t obs_bytes = static_cast<std::size_t>(policy_->observation().bytes());
  // Flatten every chunk into one batch, with GAE computed per chunk on the scaled rewards.
  std::size_t total = 0;
  for (const auto& c : chunks) {
    if (static_cast<std::size_t>(c.observation_size) != obs_bytes) {
      throw std::invalid_argument(
          fmt::format("PpoLearner::update: chunk {} of '{}' has {}-byte observations, the policy takes {}", c.sequence,
                      c.actor_id, c.observation_size, obs_bytes));
    }
    if (policy_->uses_hints() && c.hints.size() != c.transitions()) {
      throw std::invalid_argument(fmt::format("PpoLearner::update: chunk {} of '{}' has {} hints for {} transitions",
                                              c.sequence, c.actor_id, c.hints.size(), c.transitions()));
    }
    total += c.transitions();
  }
  if (total == 0) throw std::invalid_argument("PpoLearner::update: no transitions");
  observations_.resize(total * obs_bytes);
  actions_.resize(total);
  hints_.resize(policy_->uses_hints() ? total : 0);
  log_probs_.resize(total);
  values_.resize(total);
  advantages_.resize(total);
  returns_.resize(total);
  std::size_t offset = 0;
  std::vector<float> scaled;
  for (const auto& c : chunks) {
    const std::size_t n = c.transitions();
    scaled.resize(n);
    for (std::size_t i = 0; i < n; ++i) scaled[i] = c.rewards[i] * config_.reward_scale;
    rl::compute_gae(scaled, c.values, c.dones, c.moves, c.bootstrap_values, c.num_steps, c.num_envs,
                    rl::GaeParams{config_.gamma, config_.gae_lambda}, std::span(advantages_).subspan(offset, n),
                    std::span(returns_).subspan(offset, n));
    std::memcpy(observations_.data() + offset * obs_bytes, c.observations.data(), n * obs_bytes);
    std::memcpy(actions_.data() + offset, c.actions.data(), n);
    if (!hints_.empty()) std::memcpy(hints_.data() + offset, c.hints.data(), n);
    std::memcpy(log_probs_.data() + offset, c.log_probs.data(), n * sizeof(float));
    std::memcpy(values_.data() + offset, c.values.data(), n * sizeof(float));
    offset += n;
  }

  nn::ParameterStore& params = policy_->parameters();
  const float saved_lr = adam_.lr();
  const std::int64_t saved_steps = adam_.steps();
  const nn::Rng saved_rng = rng_;
  if (abandon) {
    saved_values_.assign(params.values().begin(), params.values().end());
    saved_m_.assign(adam_.m().begin(), adam_.m().end());
    saved_v_.assign(adam_.v().begin(), adam_.v().end());
  }
  auto abandoned = [&] {
    if (!abandon || !abandon()) return false;
    params.set_values(saved_values_);
    std::copy(saved_m_.begin(), saved_m_.end(), adam_.m().begin());
    std::copy(saved_v_.begin(), saved_v_.end(), adam_.v().begin());
    adam_.set_steps(saved_steps);
    adam_.set_lr(saved_lr);
    rng_ = saved_rng;
    return true;
  };

  UpdateMetrics metrics;
  metrics.explained_variance = explained_variance(values_, returns_);
  const auto lr0 = static_cast<float>(config_.learning_rate);
  adam_.set_lr(config_.anneal_lr ? nn::linear_anneal(lr0, update, num_updates) : lr0);
  metrics.learning_rate = adam_.lr();
  const nn::PpoLossConfig loss_config{.clip_coef = config_.clip_coef,
                                      .clip_vloss = config_.clip_vloss,
                                      .ent_coef = config_.ent_coef,
                                      .vf_coef = config_.vf_coef,
                                      .norm_adv = config_.norm_adv};
  const std::size_t minibatch = std::max<std::size_t>(1, total / static_cast<std::size_t>(config_.num_minibatches));
  std::vector<int> order(total);
  nn::ThreadPool* pool = &policy_->model().graph().pool();
  double grad_norm_sum = 0.0;
  for (int epoch = 0; epoch < config_.update_epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = total - 1; i > 0; --i) std::swap(order[i], order[rng_.next() % (i + 1)]);  // Fisher-Yates
    for (std::size_t start = 0; start + minibatch <= total; start += minibatch) {
      if (abandoned()) {
        UpdateMetrics none;
        none.abandoned = true;
        return none;
      }
      gather(std::span<const int>(order).subspan(start, minibatch));
      const int b = static_cast<int>(minibatch);
      const nn::Tensor* head = &policy_->model().forward(mb_obs_, b);
      if (policy_->uses_hints()) {  // the prior is a constant shift of the logits: same gradient, new log-probs
        biased_head_ = *head;
        policy_->add_prior(biased_head_.values(), mb_hints_);
        head = &biased_head_;
      }
      const nn::PpoLossMetrics m =
          nn::ppo_loss(*head, nn::PpoMinibatch{mb_actions_, mb_log_probs_, mb_advantages_, mb_returns_, mb_values_},
                       loss_config, grad_);
      if (config_.prior_kl_coef > 0.0F) {
        metrics.prior_kl += policy_->add_prior_kl(head->values(), mb_hints_, config_.prior_kl_coef, grad_.values());
      }
      params.zero_grads();
      policy_->model().backward(grad_);
      grad_norm_sum += nn::clip_grad_norm(params.grads(), config_.max_grad_norm, pool);
      adam_.step(params, pool);
      metrics.loss.loss += m.loss;
      metrics.loss.pg_loss += m.pg_loss;
      metrics.loss.v_loss += m.v_loss;
      metrics.loss.entropy += m.entropy;
      metrics.loss.old_approx_kl += m.old_approx_kl;
      metrics.loss.approx_kl += m.approx_kl;
      metrics.loss.clipfrac += m.clipfrac;
      ++metrics.minibatches;
    }
    ++metrics.epochs_run;
  }
  const double k = std::max(1, metrics.minibatches);
  metrics.loss.loss /= k;
  metrics.loss.pg_loss /= k;
  metrics.loss.v_loss /= k;
  metrics.loss.entropy /= k;
  metrics.loss.old_approx_kl /= k;
  metrics.loss.approx_kl /= k;
  metrics.loss.clipfrac /= k;
  metrics.grad_norm = grad_norm_sum / k;
  metrics.prior_kl /= k;
  return metrics;
}

}  // namespace surveyor::learner
