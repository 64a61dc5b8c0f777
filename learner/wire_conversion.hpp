#pragma once
// The one place where RL values become wire messages and back: rl::RolloutChunk <-> wire::TrajectoryChunk
// (observations palette-encoded, 4x smaller) and the policy's ParameterStore <-> wire::PolicyWeights (the
// tensors in layout order without the store's alignment padding, with a CRC). Used by the actors and the
// distributed learner; neither common/rl nor common/wire knows the other.
#include <cstdint>
#include <string>

#include "common/rl/policy.hpp"
#include "common/rl/rollout.hpp"
#include "common/wire/messages.hpp"

namespace surveyor::learner {

// `obs_side`: observations are obs_side x obs_side images (PpoConfig::obs_output) of one or more channels.
// `out` keeps its buffers' capacity.
void to_wire(const rl::RolloutChunk& chunk, int obs_side, wire::TrajectoryChunk& out);
// The reverse, for a chunk that passed wire::validate_chunk. Throws std::invalid_argument (naming the
// actor and chunk) if the observations do not decode.
void from_wire(const wire::TrajectoryChunk& chunk, rl::RolloutChunk& out);

// The architecture name carried in PolicyWeights::model.
inline constexpr const char* kPolicyModelName = "surveyor.actor_critic";

// `out` keeps its buffers' capacity.
void weights_to_wire(const rl::Policy& policy, std::uint64_t version, std::uint64_t learner_update,
                     wire::PolicyWeights& out);
// Loads weights that passed wire::validate_weights into `policy`. Throws std::invalid_argument naming the
// first tensor whose name or shape differs from the policy's (a learner and actor with different configs).
void load_wire_weights(const wire::PolicyWeights& weights, rl::Policy& policy);

}  // namespace surveyor::learner
