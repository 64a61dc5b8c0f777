#pragma once
// Learning-rate schedules. CleanRL anneals PPO's learning rate linearly to zero over the run:
//   lr(update) = (1 - (update - 1) / num_updates) * lr0,   update = 1, 2, ..., num_updates.
#include <algorithm>
#include <cstdint>

namespace surveyor::nn {

[[nodiscard]] inline float linear_anneal(float initial, std::int64_t update, std::int64_t num_updates) {
  if (num_updates <= 0) return initial;
  const double frac = 1.0 - static_cast<double>(update - 1) / static_cast<double>(num_updates);
  return static_cast<float>(std::clamp(frac, 0.0, 1.0) * initial);
}

}  // namespace surveyor::nn
