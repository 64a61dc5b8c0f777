#pragma once
// Helpers the PPO config tests share.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/planning/frontier_planner.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::testing {

// A PPO config small enough for unit tests: the 64 x 64 one-channel view, 1 NN thread.
inline learner::PpoConfig small_ppo_config(int num_envs, int num_steps, std::uint64_t seed) {
  learner::PpoConfig c;
  c.obs_window = 64;
  c.obs_output = 64;
  c.num_envs = num_envs;
  c.num_steps = num_steps;
  c.threads = 1;
  c.seed = seed;
  return c;
}

// validate(c)'s error message, or "accepted".
inline std::string validation_message(const learner::PpoConfig& c) {
  try {
    learner::validate(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

// The frontier planner forgetting its previous goal before every move, as the goal actions' ranking does: the
// reference an untrained greedy goal policy with the prior must move as.
class ResetEveryMove final : public planning::Planner {
 public:
  explicit ResetEveryMove(const planning::FrontierConfig& config = {}) : planner_(config) {}
  [[nodiscard]] std::string name() const override { return "frontier(reset every move)"; }
  std::optional<int> act(const planning::PlannerInput& input) override {
    planner_.reset();
    return planner_.act(input);
  }

 private:
  planning::FrontierPlanner planner_;
};

}  // namespace surveyor::testing
