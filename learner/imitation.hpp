#pragma once
// Imitation warm start for PPO: the cost-utility frontier planner drives the training envs for a while, and
// the actor-critic is fitted to it by behaviour cloning (cross-entropy on the planner's moves) while its
// value head regresses the discounted returns of those episodes under PPO's own (scaled) reward. PPO then
// starts from a policy that already explores like the baseline, with a critic that fits it, instead of from
// a random walk (which on d1 exposes ~20% of a building in 400 steps and, for PPO on 2 cores, takes millions
// of steps to leave). docs/RESULTS.md compares both starts.
//
// The demonstrations use training maps only, with the same VecEnv (seeded map and start choice) PPO uses.
// bc_dagger_rounds > 0 adds DAgger rounds: the cloned policy drives, the planner labels, the policy is
// refitted on everything collected so far.
#include <cstdint>
#include <vector>

#include "common/grid/map.hpp"
#include "common/rl/policy.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::learner {

struct Demonstrations {
  int observation_size = 0;
  std::vector<std::uint8_t> observations;  // [n * observation_size]
  std::vector<int> actions;                // [n] the planner's moves (goal labels: the cheapest rank)
  std::vector<float> returns;              // [n] discounted returns of the scaled reward (gamma); goal labels: none
  std::vector<float> costs;                // goal labels only: [n * 8] each rank's cost in steps (bc_labels)
  std::vector<bool> validation;            // goal labels only: [n] held out of fitting (maps with index % 10 == 9)
  int episodes = 0;                        // episodes finished during collection
  int successes = 0;                       // of which reached the target
  [[nodiscard]] std::size_t size() const { return actions.size(); }
};

// Runs config.bc_steps env steps on config.num_envs envs, every step labelled with the frontier planner's
// (tuned defaults) move. With `driver` null the planner also drives (behaviour cloning); with a policy, the
// policy's sampled move is executed instead (DAgger: the labels then cover the states the policy itself
// reaches, which plain cloning never shows it). `seed` drives the map / start choice and sampling.
// Progress goes to stderr every log_every_seconds.
[[nodiscard]] Demonstrations collect_demonstrations(const PpoConfig& config, const std::vector<Map>& maps,
                                                    std::uint64_t seed, rl::Policy* driver = nullptr);
// The states of config.bc_labels (a `surveyor goal-labels` file made on `maps`), replayed into the config's
// observation, each with its ranks' costs (PpoConfig::bc_labels). Throws std::runtime_error naming the file
// for a bad file, labels made on other maps, or labels that do not replay.
[[nodiscard]] Demonstrations label_demonstrations(const PpoConfig& config, const std::vector<Map>& maps);
// Appends `more` to `into` (same observation size).
void append(Demonstrations& into, const Demonstrations& more);

struct ImitationMetrics {
  double cross_entropy = 0.0;  // last epoch, mean
  double accuracy = 0.0;       // last epoch: fraction of samples whose greedy action is the planner's
  double value_loss = 0.0;     // last epoch: 0.5 * mean (V - R)^2
  int epochs = 0;
  // Goal labels: the mean over the held-out states of cost(greedy rank) - cost(rank 0), in steps: below 0,
  // one greedy decision there saves steps over the planner's on states the fit never saw.
  double validation_gain = 0.0;
  double training_gain = 0.0;  // the same over the fitted states
};

// bc_epochs passes of shuffled minibatches (PPO's minibatch size) with Adam at bc_learning_rate. Goal labels
// (demos.costs) fit the policy's distribution, the action prior on rank 0 included, to the soft targets
// (PpoConfig::bc_labels); the value head is left to PPO.
ImitationMetrics train_imitation(const PpoConfig& config, const Demonstrations& demos, rl::Policy& policy,
                                 std::uint64_t seed);

}  // namespace surveyor::learner
