#include "learner/imitation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <span>
#include <stdexcept>

#include <fmt/format.h>

#include "common/nn/losses/categorical.hpp"
#include "common/nn/optim/adam.hpp"
#include "common/nn/optim/grad_clip.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/predict/dataset.hpp"
#include "common/rl/gae.hpp"
#include "common/rl/goal_label_file.hpp"
#include "common/rl/vec_env.hpp"

namespace surveyor::learner {
namespace {

// PpoConfig::bc_labels' target over the ranks for one state's costs; returns its most likely rank.
int soft_target(std::span<const float> costs, const PpoConfig& config, std::span<float> target) {
  float adjusted[rl::kGoalActions];
  std::copy(costs.begin(), costs.end(), adjusted);
  adjusted[0] -= static_cast<float>(config.bc_label_margin);
  const auto best = static_cast<int>(std::min_element(adjusted, adjusted + rl::kGoalActions) - adjusted);
  double sum = 0.0;
  for (int k = 0; k < rl::kGoalActions; ++k) {
    target[static_cast<std::size_t>(k)] =
        static_cast<float>(std::exp(-(adjusted[k] - adjusted[best]) / config.bc_label_temperature));
    sum += target[static_cast<std::size_t>(k)];
  }
  for (float& t : target) t = static_cast<float>(t / sum);
  return best;
}

}  // namespace

void append(Demonstrations& into, const Demonstrations& more) {
  if (into.size() == 0) {
    into = more;
    return;
  }
  if (into.observation_size != more.observation_size)
    throw std::invalid_argument("append: demonstrations of different observation sizes");
  if (into.costs.empty() != more.costs.empty())
    throw std::invalid_argument("append: goal-labelled and planner demonstrations do not mix");
  into.observations.insert(into.observations.end(), more.observations.begin(), more.observations.end());
  into.actions.insert(into.actions.end(), more.actions.begin(), more.actions.end());
  into.returns.insert(into.returns.end(), more.returns.begin(), more.returns.end());
  into.costs.insert(into.costs.end(), more.costs.begin(), more.costs.end());
  into.validation.insert(into.validation.end(), more.validation.begin(), more.validation.end());
  into.episodes += more.episodes;
  into.successes += more.successes;
}

Demonstrations label_demonstrations(const PpoConfig& config, const std::vector<Map>& maps) {
  const std::vector<rl::GoalLabelRecord> records = rl::read_goal_labels(config.bc_labels);
  if (records.empty()) throw std::runtime_error(fmt::format("{}: no goal labels in the file", config.bc_labels));
  rl::check_goal_label_maps(records, maps, config.bc_labels);
  rl::check_goal_label_settings(records,
                                rl::GoalLabelSettings{config.target_exposure, config.max_steps, config.goal_max_moves},
                                config.bc_labels);
  constexpr int kBatch = 64;  // states replayed together
  rl::VecEnv envs(vec_env_config(config, kBatch, config.seed), maps);
  Demonstrations d;
  d.observation_size = envs.observation_size();
  const auto obs = static_cast<std::size_t>(d.observation_size);
  d.observations.resize(records.size() * obs);
  rl::VecEnvSnapshot snapshot = envs.snapshot();
  for (std::size_t begin = 0; begin < records.size(); begin += kBatch) {
    const std::size_t n = std::min<std::size_t>(kBatch, records.size() - begin);
    for (std::size_t k = 0; k < kBatch; ++k) {  // a short last batch repeats its first state
      const rl::GoalLabelRecord& r = records[begin + (k < n ? k : 0)];
      snapshot.envs[k] = rl::EnvSnapshot{r.map_index, r.label.start_cell, r.label.moves, false};
    }
    try {
      envs.restore(snapshot);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("{}: labels {}-{} do not replay on their maps: {}", config.bc_labels,
                                           begin + 1, begin + n, e.what()));
    }
    std::memcpy(d.observations.data() + begin * obs, envs.observations().data(), n * obs);
  }
  for (const rl::GoalLabelRecord& r : records) {
    float costs[rl::kGoalActions];
    for (int k = 0; k < rl::kGoalActions; ++k) {
      const rl::GoalOutcome& o = r.label.outcomes[static_cast<std::size_t>(k)];
      costs[k] = static_cast<float>(
          o.success ? o.steps : config.max_steps + 1000.0 * (config.target_exposure - o.final_exposure));
      d.costs.push_back(costs[k]);
    }
    float target[rl::kGoalActions];
    const int cheapest = soft_target(costs, config, target);
    d.actions.push_back(cheapest);
    d.validation.push_back(r.map_index % 10 == 9);
  }
  return d;
}

Demonstrations collect_demonstrations(const PpoConfig& config, const std::vector<Map>& maps, std::uint64_t seed,
                                      rl::Policy* driver) {
  rl::VecEnv envs(vec_env_config(config, config.num_envs, seed), maps);
  const int n = envs.num_envs();
  const auto un = static_cast<std::size_t>(n);
  std::vector<std::unique_ptr<planning::FrontierPlanner>> planners;
  planners.reserve(un);
  for (int i = 0; i < n; ++i)
    planners.push_back(std::make_unique<planning::FrontierPlanner>(hint_planner_config(config)));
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
  rl::compute_gae(rewards, zeros, dones, {}, zero_bootstrap, steps, n, rl::GaeParams{config.gamma, 1.0F}, advantages,
                  d.returns);
  return d;
}

namespace {

// Greedy ranks' mean cost over rank 0's (steps) on the label states in `which` (goal labels).
double greedy_gain(const Demonstrations& demos, rl::Policy& policy, const std::vector<std::size_t>& which) {
  if (which.empty()) return 0.0;
  const auto obs = static_cast<std::size_t>(demos.observation_size);
  constexpr std::size_t kBatch = 256;
  std::vector<std::uint8_t> batch_obs(kBatch * obs);
  const std::vector<std::uint8_t> hints(kBatch, 0);  // the prior sits on rank 0, the planner's own goal
  std::vector<float> out;
  double gain = 0.0;
  for (std::size_t begin = 0; begin < which.size(); begin += kBatch) {
    const std::size_t n = std::min(kBatch, which.size() - begin);
    for (std::size_t k = 0; k < n; ++k)
      std::memcpy(batch_obs.data() + k * obs, demos.observations.data() + which[begin + k] * obs, obs);
    const nn::Tensor& head = policy.model().forward(std::span(batch_obs).first(n * obs), static_cast<int>(n));
    out.assign(head.values().begin(), head.values().begin() + static_cast<std::ptrdiff_t>(n * rl::kNetOutputs));
    policy.add_prior(out, std::span(hints).first(n));
    for (std::size_t k = 0; k < n; ++k) {
      const auto a = static_cast<std::size_t>(
          nn::argmax(std::span<const float>(out).subspan(k * rl::kNetOutputs, rl::kNumActions)));
      const std::size_t i = which[begin + k] * rl::kGoalActions;
      gain += demos.costs[i + a] - demos.costs[i];
    }
  }
  return gain / static_cast<double>(which.size());
}

}  // namespace

ImitationMetrics train_imitation(const PpoConfig& config, const Demonstrations& demos, rl::Policy& policy,
                                 std::uint64_t seed) {
  if (demos.size() == 0) throw std::invalid_argument("train_imitation: no demonstrations");
  if (demos.observation_size != policy.observation().bytes()) {
    throw std::invalid_argument(
        fmt::format("train_imitation: {}-byte demonstrations for a policy of {}-byte observations",
                    demos.observation_size, policy.observation().bytes()));
  }
  const bool labels = !demos.costs.empty();
  // A goal rank means the same in a mirrored or turned world, so label states may be seen under any of the
  // square's 8 symmetries (the image is square and agent-centred; the goal channels turn with it).
  const bool symmetries = labels && config.bc_label_symmetries;
  const int side = policy.observation().output;
  std::vector<std::size_t> fit, held_out;
  for (std::size_t i = 0; i < demos.size(); ++i) (labels && demos.validation[i] ? held_out : fit).push_back(i);
  if (fit.empty()) throw std::invalid_argument("train_imitation: every labelled state is held out");
  const std::size_t total = fit.size();
  const auto obs = static_cast<std::size_t>(demos.observation_size);
  const std::size_t minibatch = std::min<std::size_t>(total, static_cast<std::size_t>(config.minibatch_size()));
  nn::Adam adam(policy.parameters(), nn::AdamConfig{.lr = static_cast<float>(config.bc_learning_rate)});
  nn::ThreadPool* pool = &policy.model().graph().pool();
  nn::Rng rng(seed ^ 0x1A1AULL);
  std::vector<std::size_t> order;
  std::vector<std::uint8_t> mb_obs(minibatch * obs);
  const std::vector<std::uint8_t> hints(minibatch, 0);
  std::vector<float> logits;
  nn::Tensor grad;
  ImitationMetrics m;
  float lp[rl::kNumActions], target[rl::kNumActions];
  for (int epoch = 0; epoch < config.bc_epochs; ++epoch) {
    order = fit;
    for (std::size_t i = total - 1; i > 0; --i) std::swap(order[i], order[rng.next() % (i + 1)]);
    double ce = 0.0, correct = 0.0, vloss = 0.0;
    std::size_t seen = 0;
    for (std::size_t start = 0; start + minibatch <= total; start += minibatch) {
      for (std::size_t k = 0; k < minibatch; ++k) {
        const std::span<const std::uint8_t> src(demos.observations.data() + order[start + k] * obs, obs);
        const std::span<std::uint8_t> dst(mb_obs.data() + k * obs, obs);
        if (symmetries) {
          predict::apply_symmetry(src, side, side, static_cast<int>(rng.next() % predict::kSymmetries), dst,
                                  policy.observation().channels());
        } else {
          std::copy(src.begin(), src.end(), dst.begin());
        }
      }
      const nn::Tensor& head = policy.model().forward(mb_obs, static_cast<int>(minibatch));
      logits.assign(head.values().begin(), head.values().end());
      // Goal labels fit the policy's own distribution, the prior included; planner demonstrations (as
      // measured in docs/RESULTS.md) fit the network's.
      if (labels) policy.add_prior(logits, hints);
      grad.resize(static_cast<int>(minibatch), head.shape());
      std::fill(grad.values().begin(), grad.values().end(), 0.0F);
      const float inv = 1.0F / static_cast<float>(minibatch);
      for (std::size_t k = 0; k < minibatch; ++k) {
        const std::size_t i = order[start + k];
        const std::span<const float> row = std::span<const float>(logits).subspan(k * rl::kNetOutputs, rl::kNetOutputs);
        const std::span<float> g = grad.values().subspan(k * rl::kNetOutputs, rl::kNetOutputs);
        nn::log_softmax(row.subspan(0, rl::kNumActions), lp);
        const int a = demos.actions[i];
        correct += nn::argmax(row.subspan(0, rl::kNumActions)) == a ? 1.0 : 0.0;
        if (labels) {
          (void)soft_target(std::span(demos.costs).subspan(i * rl::kGoalActions, rl::kGoalActions), config, target);
          for (int j = 0; j < rl::kNumActions; ++j) {  // d(-sum t log p)/dz = p - t
            ce -= target[j] * lp[j];
            g[static_cast<std::size_t>(j)] = (std::exp(lp[j]) - target[j]) * inv;
          }
          continue;  // the value head is PPO's to fit
        }
        ce -= lp[a];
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
    if (labels) {
      m.training_gain = greedy_gain(demos, policy, fit);
      m.validation_gain = greedy_gain(demos, policy, held_out);
      fmt::print(stderr,
                 "[imitation] epoch {}/{}  cross-entropy {:.3f}  greedy = cheapest rank {:.1f}%  greedy vs the "
                 "planner's decision: {:+.2f} steps on {} fitted states, {:+.2f} on {} held-out states\n",
                 m.epochs, config.bc_epochs, m.cross_entropy, 100.0 * m.accuracy, m.training_gain, fit.size(),
                 m.validation_gain, held_out.size());
      continue;
    }
    fmt::print(stderr,
               "[imitation] epoch {}/{}  cross-entropy {:.3f}  agreement with the planner {:.1f}%  value loss {:.4f}\n",
               m.epochs, config.bc_epochs, m.cross_entropy, 100.0 * m.accuracy, m.value_loss);
  }
  return m;
}

}  // namespace surveyor::learner
