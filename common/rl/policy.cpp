#include "common/rl/policy.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "common/nn/losses/categorical.hpp"

namespace surveyor::rl {

Policy::Policy(std::unique_ptr<models::ActorCritic> model, const sim::ObservationConfig& observation, float hint_weight,
               const GoalActionConfig& goal_actions)
    : model_(std::move(model)), observation_(observation), hint_weight_(hint_weight), goal_actions_(goal_actions) {
  sim::validate_observation_config(observation_);
  validate_goal_action_config(goal_actions_);
  if (observation_.goal_channels != (goal_actions_.enabled() ? kGoalActions : 0)) {
    throw std::invalid_argument(fmt::format("Policy: observation goal_channels = {} do not fit {}",
                                            observation_.goal_channels,
                                            goal_actions_.enabled() ? "goal actions (8)" : "move actions (0)"));
  }
  if (!(hint_weight >= 0.0F && std::isfinite(hint_weight)))
    throw std::invalid_argument(fmt::format("Policy: hint weight {} must be finite and >= 0", hint_weight));
  const models::ActorCriticConfig& c = model_->config();
  if (c.height != observation_.output || c.width != observation_.output || c.channels != observation_.channels() ||
      c.num_actions != kNumActions) {
    throw std::invalid_argument(fmt::format(
        "Policy: network takes {}x{}x{} images to {} actions, expected {}x{}x{} to {}", c.height, c.width, c.channels,
        c.num_actions, observation_.output, observation_.output, observation_.channels(), kNumActions));
  }
}

std::span<const float> Policy::network_forward(std::span<const std::uint8_t> observations, int batch) {
  const auto bytes = static_cast<std::size_t>(observation_.bytes());
  if (observations.size() != bytes * static_cast<std::size_t>(batch)) {
    throw std::invalid_argument(fmt::format("Policy::forward: {} bytes for a batch of {} images of {} bytes",
                                            observations.size(), batch, bytes));
  }
  return model_->forward(observations, batch).values();
}

std::span<const float> Policy::forward(std::span<const std::uint8_t> observations, int batch,
                                       std::span<const std::uint8_t> hints) {
  const std::span<const float> out = network_forward(observations, batch);
  if (!uses_hints()) return out;
  biased_.assign(out.begin(), out.end());
  add_prior(biased_, hints);
  return biased_;
}

void Policy::add_prior(std::span<float> outputs, std::span<const std::uint8_t> hints) const {
  if (!uses_hints()) return;
  if (outputs.size() != hints.size() * kNetOutputs) {
    throw std::invalid_argument(
        fmt::format("Policy: {} hints for {} network outputs (the policy needs one hint per observation)", hints.size(),
                    outputs.size() / kNetOutputs));
  }
  for (std::size_t i = 0; i < hints.size(); ++i) {
    if (hints[i] == kNoHint) continue;
    if (hints[i] >= kNumActions)
      throw std::invalid_argument(fmt::format("Policy: hint {} is {}, not a move 0..7 or {}", i, hints[i], kNoHint));
    outputs[i * kNetOutputs + hints[i]] += hint_weight_;
  }
}

double Policy::add_prior_kl(std::span<const float> outputs, std::span<const std::uint8_t> hints, float coef,
                            std::span<float> grad) const {
  if (outputs.size() != hints.size() * kNetOutputs || grad.size() != outputs.size()) {
    throw std::invalid_argument(fmt::format("Policy::add_prior_kl: {} outputs, {} gradients for {} hints",
                                            outputs.size(), grad.size(), hints.size()));
  }
  if (hints.empty()) return 0.0;
  // log prior: w - log(e^w + 7) at the hint, -log(e^w + 7) elsewhere.
  const double log_norm = std::log(std::exp(static_cast<double>(hint_weight_)) + (kNumActions - 1));
  const double inv_n = 1.0 / static_cast<double>(hints.size());
  double total = 0.0;
  float lp[kNumActions];
  for (std::size_t i = 0; i < hints.size(); ++i) {
    if (hints[i] == kNoHint) continue;
    nn::log_softmax(outputs.subspan(i * kNetOutputs, kNumActions), lp);
    double kl = 0.0;
    double pi[kNumActions], log_ratio[kNumActions];  // pi_a, log pi_a - log q_a
    for (int a = 0; a < kNumActions; ++a) {
      pi[a] = std::exp(static_cast<double>(lp[a]));
      log_ratio[a] = lp[a] - ((a == hints[i] ? hint_weight_ : 0.0) - log_norm);
      kl += pi[a] * log_ratio[a];
    }
    total += kl;
    // d KL / d z_a = pi_a (log pi_a - log q_a - KL)
    for (int a = 0; a < kNumActions; ++a) {
      grad[i * kNetOutputs + static_cast<std::size_t>(a)] +=
          static_cast<float>(coef * inv_n * pi[a] * (log_ratio[a] - kl));
    }
  }
  return total * inv_n;
}

void Policy::act(std::span<const std::uint8_t> observations, int batch, nn::Rng& rng, std::span<int> actions,
                 std::span<float> log_probs, std::span<float> values, std::span<const std::uint8_t> hints) {
  const std::span<const float> out = forward(observations, batch, hints);
  float lp[kNumActions];
  for (int i = 0; i < batch; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const std::span<const float> logits = out.subspan(k * kNetOutputs, kNumActions);
    const int a = nn::sample_categorical(logits, rng);
    nn::log_softmax(logits, lp);
    actions[k] = a;
    log_probs[k] = lp[a];
    values[k] = out[k * kNetOutputs + kNumActions];
  }
}

void Policy::act_greedy(std::span<const std::uint8_t> observations, int batch, std::span<int> actions,
                        std::span<const std::uint8_t> hints) {
  const std::span<const float> out = forward(observations, batch, hints);
  for (int i = 0; i < batch; ++i) {
    const auto k = static_cast<std::size_t>(i);
    actions[k] = nn::argmax(out.subspan(k * kNetOutputs, kNumActions));
  }
}

void Policy::values(std::span<const std::uint8_t> observations, int batch, std::span<float> values) {
  const std::span<const float> out = network_forward(observations, batch);  // the prior moves no value
  for (int i = 0; i < batch; ++i)
    values[static_cast<std::size_t>(i)] = out[static_cast<std::size_t>(i) * kNetOutputs + kNumActions];
}

}  // namespace surveyor::rl
