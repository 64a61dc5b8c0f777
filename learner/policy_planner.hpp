#pragma once
// A trained PPO policy as a planning::Planner, so `surveyor eval` runs it exactly like the frontier
// planners: the state image is encoded from the knowledge map with the observation settings stored in
// the checkpoint, and the policy picks the most probable move (or samples one).
//
// Frontier fallback (optional): a policy can stall (oscillate, or press against a wall) where its training
// never took it. When `fallback_after` > 0 and that many consecutive moves exposed no new cell, the
// cost-utility frontier planner takes over for the rest of the episode. (Handing control back at the first
// new cell made the fallback nearly useless: the frontier planner exposes a cell within a move or two and
// the policy walked straight back into the place where it stalled.) The number of fallback moves is
// reported, so a result that leans on the baseline shows it.
//
// A policy with an action prior (rl::Policy::uses_hints) gets its hint from its own frontier planner with
// the default settings, asked at every state of the episode as in training (rl::VecEnv).
// A policy over goal actions (rl::Policy::goal_actions) decides among the ranked goals at a decision point
// and the planner returns the moves that carry the decision out, one per act(), as rl::VecEnv does.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/nn/rng.hpp"
#include "common/planning/frontier_planner.hpp"
#include "common/planning/planner.hpp"
#include "common/rl/goal_actions.hpp"
#include "common/rl/policy.hpp"

namespace surveyor::learner {

struct PolicyPlannerOptions {
  bool sample = false;     // sample from the policy instead of taking its most probable move
  std::uint64_t seed = 1;  // for sampling
  int fallback_after = 0;  // 0 = never fall back; else moves without a new cell before the frontier planner steps in
  planning::FrontierConfig fallback;  // the fallback planner's settings
};

class PolicyPlanner final : public planning::Planner {
 public:
  PolicyPlanner(std::unique_ptr<rl::Policy> policy, const PolicyPlannerOptions& options);

  [[nodiscard]] std::string name() const override;
  void reset() override;
  // Sampling restarts from the stream (options.seed, episode).
  void seed_episode(std::uint64_t episode) override { rng_ = nn::Rng::stream(options_.seed, episode); }
  std::optional<int> act(const planning::PlannerInput& input) override;

  // Moves decided by the fallback planner since construction (over all episodes).
  [[nodiscard]] std::int64_t fallback_moves() const override { return fallback_moves_; }
  // Goal actions: per action (goal rank or planner), the decisions the policy made; moves: empty.
  [[nodiscard]] std::vector<std::int64_t> decisions() const override { return decisions_; }

 private:
  int choose(std::span<const std::uint8_t> hints);  // the policy's action for observation_

  std::unique_ptr<rl::Policy> policy_;
  PolicyPlannerOptions options_;
  planning::FrontierPlanner fallback_;
  planning::FrontierPlanner hint_planner_;
  nn::Rng rng_;
  rl::GoalActions goals_;
  std::vector<std::uint8_t> observation_, scratch_;
  int last_exposed_ = -1;
  int stalled_moves_ = 0;
  bool falling_back_ = false;
  std::int64_t fallback_moves_ = 0;
  std::vector<std::int64_t> decisions_;  // [kGoalActions] with goal actions, else empty
};

}  // namespace surveyor::learner
