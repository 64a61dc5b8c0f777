#pragma once
// Helpers the PPO config tests share.
#include <stdexcept>
#include <string>

#include "learner/ppo_config.hpp"

namespace surveyor::testing {

// validate(c)'s error message, or "accepted".
inline std::string validation_message(const learner::PpoConfig& c) {
  try {
    learner::validate(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace surveyor::testing
