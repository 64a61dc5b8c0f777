#include "learner/imitation.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "common/nn/losses/categorical.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/optim/grad_clip.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/rl/gae.hpp"
#include "common/rl/vec_env.hpp"

namespace surveyor::learner {

void append(Demonstrations& into, const Demonstrations& more) {
  if (into.size() == 0) {
    into = more;
    return;
  }
  if (into.observation_size != more.observation_size)
    throw std::invalid_argument("append: demonstrations of different observation sizes");
  into.observations.insert(into.observations.end(), more.observations.begin(), more.observations.end());
  into.actions.insert(into.actions.end(), more.actions.begin(), more.actions.end());
  into.returns.insert(into.returns.end(), more.returns.begin(), more.returns.end());
  into.episodes += more.episodes;
  into.successes += more.successes;
}

Demonstrations collect_demonstrations(const PpoConfig& config, const std::vector<Map>& maps, std::uint64_t seed,
                                      rl::Policy* driver) {
  rl::VecEnv envs(vec_env_config(config, config.num_envs, seed), maps);
  const int n = envs.num_envs();
  const auto un = static_cast<std::size_t>(n);
  std::vector<std::unique_ptr<planning::FrontierPlanner>> planners;
  planners.reserve(un);
  for (int i = 0; i < n; ++i)
    planners.push_back(std::make_unique<planning::FrontierPlanner>(planning::FrontierConfig{}));
  const int steps = static_cast<int>((config.bc_steps + n - 1) / n);
  Demonstrations d;
  d.observation_size = envs.observation_size();
  const auto obs = static_cast<std::size_t>(d.observation_size);
  d.observations.resize(static_cast<std::size_t>(steps) * un * obs);
  d.actions.resize(static_cast<std::size_t>(steps) * un);
  std::vector<float> rewards(d.actions.size()), dones(d.actions.size());
  std::vector<int> actions(un), labels(un);
  std::vector<float> log_probs(un), values(un);
  std::vector<float> step_rewards(un), step_dones(un);
  std::vector<rl::EpisodeStats> finished;
  nn::Rng rng(seed ^ 0xB0C0ULL);
  auto last_log = std::chrono::steady_clock::now();
  for (int t = 0; t < steps; ++t) {
    const auto base = static_cast<std::size_t>(t) * un;
    std::memcpy(d.observations.data() + base * obs, envs.observations().data(), un * obs);
    for (int i = 0; i < n; ++i) {
      const sim::MappingEnv& env = envs.env(i);
      const std::optional<int> a =
          planners[static_cast<std::size_t>(i)]->act({env.knowledge(), env.agent(), env.rays()});
      // Nothing reachable left to explore (rare): any move; the episode ends at the step limit.
      labels[static_cast<std::size_t>(i)] = a ? *a : static_cast<int>(rng.next() % rl::kNumActions);
    }
    if (driver != nullptr) {
      driver->act(envs.observations(), n, rng, actions, log_probs, values, envs.hints());
    } else {
      actions = labels;
    }
    finished.clear();
    envs.step(actions, step_rewards, step_dones, finished);
    for (std::size_t i = 0; i < un; ++i) {
      d.actions[base + i] = labels[i];
      rewards[base + i] = step_rewards[i] * config.reward_scale;
      dones[base + i] = step_dones[i];
      if (step_dones[i] > 0.0F) planners[i]->reset();
    }
    for (const auto& e : finished) {
      ++d.episodes;
      d.successes += e.success ? 1 : 0;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_log).count() >=
        config.log_every_seconds) {
      last_log = std::chrono::steady_clock::now();
      fmt::print(stderr, "[imitation] {} {}/{} steps  episodes {}  success {:.1f}%\n",
                 driver != nullptr ? "policy-driven (DAgger)" : "demonstrations", base + un, d.actions.size(),
                 d.episodes, d.episodes > 0 ? 100.0 * d.successes / d.episodes : 0.0);
    }
  }
  // Monte Carlo returns: GAE with lambda = 1 and zero values; unfinished episodes are cut at the end
  // (bootstrap 0), which underestimates only their last steps.
  const std::vector<float> zeros(d.actions.size(), 0.0F), zero_bootstrap(un, 0.0F);
  std::vector<float> advantages(d.actions.size());
  d.returns.resize(d.actions.size());
  rl::compute_gae(rewards, zeros, dones, zero_bootstrap, steps, n, rl::GaeParams{config.gamma, 1.0F}, advantages,
                  d.returns);
  return d;
}

ImitationMetrics train_imitation(const PpoConfig& config, const Demonstrations& demos, rl::Policy& policy,
                                 std::uint64_t seed) {
  if (demos.size() == 0) throw std::invalid_argument("train_imitation: no demonstrations");
  if (demos.observation_size != policy.observation().bytes()) {
    throw std::invalid_argument(
        fmt::format("train_imitation: {}-byte demonstrations for a policy of {}-byte observations",
                    demos.observation_size, policy.observation().bytes()));
  }
  const std::size_t total = demos.size();
  const auto obs = static_cast<std::size_t>(demos.observation_size);
  const std::size_t minibatch = std::min<std::size_t>(total, static_cast<std::size_t>(config.minibatch_size()));
  nn::Adam adam(policy.parameters(), nn::AdamConfig{.lr = static_cast<float>(config.bc_learning_rate)});
  nn::ThreadPool* pool = &policy.model().graph().pool();
  nn::Rng rng(seed ^ 0x1A1AULL);
  std::vector<std::size_t> order(total);
  std::vector<std::uint8_t> mb_obs(minibatch * obs);
  nn::Tensor grad;
  ImitationMetrics m;
  float lp[rl::kNumActions];
  for (int epoch = 0; epoch < config.bc_epochs; ++epoch) {
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = total - 1; i > 0; --i) std::swap(order[i], order[rng.next() % (i + 1)]);
    double ce = 0.0, correct = 0.0, vloss = 0.0;
    std::size_t seen = 0;
    for (std::size_t start = 0; start + minibatch <= total; start += minibatch) {
      for (std::size_t k = 0; k < minibatch; ++k) {
        std::memcpy(mb_obs.data() + k * obs, demos.observations.data() + order[start + k] * obs, obs);
      }
      const nn::Tensor& head = policy.model().forward(mb_obs, static_cast<int>(minibatch));
      grad.resize(static_cast<int>(minibatch), head.shape());
      std::fill(grad.values().begin(), grad.values().end(), 0.0F);
      const float inv = 1.0F / static_cast<float>(minibatch);
      for (std::size_t k = 0; k < minibatch; ++k) {
        const std::size_t i = order[start + k];
        const std::span<const float> row = head.values().subspan(k * rl::kNetOutputs, rl::kNetOutputs);
        const std::span<float> g = grad.values().subspan(k * rl::kNetOutputs, rl::kNetOutputs);
        nn::log_softmax(row.subspan(0, rl::kNumActions), lp);
        const int a = demos.actions[i];
        ce -= lp[a];
        correct += nn::argmax(row.subspan(0, rl::kNumActions)) == a ? 1.0 : 0.0;
        nn::add_log_prob_grad(lp, a, -inv, g.subspan(0, rl::kNumActions));  // d(-log p_a)/dz, averaged
        const float err = row[rl::kNumActions] - demos.returns[i];
        vloss += 0.5 * static_cast<double>(err) * err;
        g[rl::kNumActions] = config.vf_coef * err * inv;
      }
      policy.parameters().zero_grads();
      policy.model().backward(grad);
      nn::clip_grad_norm(policy.parameters().grads(), config.max_grad_norm, pool);
      adam.step(policy.parameters(), pool);
      seen += minibatch;
    }
    m.cross_entropy = ce / static_cast<double>(seen);
    m.accuracy = correct / static_cast<double>(seen);
    m.value_loss = vloss / static_cast<double>(seen);
    m.epochs = epoch + 1;
    fmt::print(stderr,
               "[imitation] epoch {}/{}  cross-entropy {:.3f}  agreement with the planner {:.1f}%  value loss {:.4f}\n",
               m.epochs, config.bc_epochs, m.cross_entropy, 100.0 * m.accuracy, m.value_loss);
  }
  return m;
}

}  // namespace surveyor::learner
