#pragma once
// How a run that does not resume gets its first policy; `train --local` and surveyor-learner share it, so a
// distributed run starts exactly as a local one with the same config:
//  - `init_from` given: that checkpoint's weights (warm_start_policy: tensors matched by name, a wider first
//    conv layer zero-padded); no imitation warm start;
//  - else bc_steps > 0: the seeded random init, then the imitation warm start on `maps` (learner/imitation.hpp:
//    frontier-planner demonstrations, behaviour cloning, bc_dagger_rounds of DAgger); the cloned policy alone
//    is saved as <checkpoint_dir>/imitation.safetensors for comparison;
//  - else the seeded random init.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/grid/map.hpp"
#include "common/rl/policy.hpp"
#include "learner/ppo_config.hpp"

namespace surveyor::learner {

struct StartedPolicy {
  std::unique_ptr<rl::Policy> policy;
  std::int64_t demonstration_steps = 0;  // labelled states the imitation warm start trained on (0: none)
};

// Throws std::invalid_argument when the imitation warm start is due but `maps` is empty, and what
// load_policy_checkpoint throws for a bad `init_from`.
[[nodiscard]] StartedPolicy start_policy(const PpoConfig& config, const std::filesystem::path& init_from,
                                         const std::vector<Map>& maps, const std::filesystem::path& checkpoint_dir,
                                         const std::string& maps_label);

}  // namespace surveyor::learner
