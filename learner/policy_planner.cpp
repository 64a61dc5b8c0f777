#include "learner/policy_planner.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/sim/observation.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::learner {

PolicyPlanner::PolicyPlanner(std::unique_ptr<rl::Policy> policy, const PolicyPlannerOptions& options)
    : policy_(std::move(policy)),
      options_(options),
      fallback_(options.fallback),
      hint_planner_(policy_->goal_actions().ranking),
      rng_(options.seed),
      goals_(policy_->goal_actions()) {
  const sim::ObservationConfig& o = policy_->observation();
  observation_.resize(static_cast<std::size_t>(o.bytes()));
  scratch_.resize(o.scratch_bytes());
  if (policy_->goal_actions().enabled()) decisions_.assign(rl::kGoalActions, 0);
}

std::string PolicyPlanner::name() const {
  std::string n = options_.sample ? "ppo (sampled)" : "ppo (greedy)";
  if (policy_->goal_actions().enabled())
    n += fmt::format(", goal actions (<= {} moves each, ranked with tour weight {})", policy_->goal_actions().max_moves,
                     policy_->goal_actions().ranking.tour_weight);
  if (policy_->goal_actions().planner_actions())
    n += fmt::format(", planner actions (lambda {:g}, then {:g})", policy_->goal_actions().ranking.lambda,
                     fmt::join(policy_->goal_actions().lambdas, ", "));
  if (policy_->uses_hints()) n += fmt::format(", frontier prior {}", policy_->hint_weight());
  if (options_.fallback_after > 0)
    n += fmt::format(", frontier fallback after {} moves without a new cell", options_.fallback_after);
  return n;
}

void PolicyPlanner::reset() {
  fallback_.reset();
  hint_planner_.reset();
  goals_.begin_episode();
  last_exposed_ = -1;
  stalled_moves_ = 0;
  falling_back_ = false;
}

std::optional<int> PolicyPlanner::act(const planning::PlannerInput& input) {
  const int exposed = input.knowledge.exposed_cells();
  if (exposed != last_exposed_) {
    stalled_moves_ = 0;
  } else {
    ++stalled_moves_;
  }
  last_exposed_ = exposed;
  if (options_.fallback_after > 0 && stalled_moves_ >= options_.fallback_after) falling_back_ = true;
  if (falling_back_) {
    const std::optional<int> a = fallback_.act(input);
    if (a) {
      ++fallback_moves_;
      return a;
    }
    // Nothing left for the frontier planner to reach: let the policy move (the episode ends at the limit).
  }
  if (policy_->goal_actions().enabled()) {
    // Carry the running decision out; at its end, decide again.
    if (std::optional<int> move = goals_.next_move(input)) return move;
    goals_.decide(input);
    if (!goals_.has_goals()) return std::nullopt;  // nothing reachable left to expose
    sim::encode_observation(input.knowledge, input.agent, policy_->observation(), observation_, scratch_,
                            goals_.goal_paths());
    const std::uint8_t hint = 0;  // the prior's action: the planner's own goal
    const int action =
        choose(policy_->uses_hints() ? std::span<const std::uint8_t>(&hint, 1) : std::span<const std::uint8_t>{});
    ++decisions_[static_cast<std::size_t>(action)];
    goals_.begin(action);
    return goals_.next_move(input);
  }
  sim::encode_observation(input.knowledge, input.agent, policy_->observation(), observation_, scratch_);
  std::uint8_t hint = rl::kNoHint;
  std::span<const std::uint8_t> hints;  // none for a policy without the prior
  if (policy_->uses_hints()) {
    const std::optional<int> h = hint_planner_.act(input);
    if (h) hint = static_cast<std::uint8_t>(*h);
    hints = std::span<const std::uint8_t>(&hint, 1);
  }
  return choose(hints);
}

int PolicyPlanner::choose(std::span<const std::uint8_t> hints) {
  int action = 0;
  if (options_.sample) {
    float log_prob = 0.0F, value = 0.0F;
    policy_->act(observation_, 1, rng_, std::span(&action, 1), std::span(&log_prob, 1), std::span(&value, 1), hints);
  } else {
    policy_->act_greedy(observation_, 1, std::span(&action, 1), hints);
  }
  return action;
}

}  // namespace surveyor::learner
