#include "learner/wire_conversion.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "common/wire/checksum.hpp"
#include "common/wire/observation_codec.hpp"

namespace surveyor::learner {

static_assert(wire::kNoHint == rl::kNoHint && wire::kNumActions == rl::kNumActions);

void to_wire(const rl::RolloutChunk& c, int obs_side, wire::TrajectoryChunk& out) {
  const int pixels = obs_side * obs_side;
  if (obs_side <= 0 || c.observation_size <= 0 || c.observation_size % pixels != 0) {
    throw std::invalid_argument(fmt::format("to_wire: chunk of '{}' has {}-byte observations, not {} x {} x channels",
                                            c.actor_id, c.observation_size, obs_side, obs_side));
  }
  out.actor_id = c.actor_id;
  out.chunk_seq = c.sequence;
  out.policy_version = c.policy_version;
  out.num_steps = static_cast<std::uint32_t>(c.num_steps);
  out.num_envs = static_cast<std::uint32_t>(c.num_envs);
  out.obs_channels = static_cast<std::uint32_t>(c.observation_size / pixels);
  out.obs_height = static_cast<std::uint32_t>(obs_side);
  out.obs_width = static_cast<std::uint32_t>(obs_side);
  wire::EncodedObservations encoded = wire::encode_observations(c.observations);
  out.obs_encoding = encoded.encoding;
  out.observations = std::move(encoded.bytes);
  out.actions.assign(c.actions.begin(), c.actions.end());
  out.hints.assign(c.hints.begin(), c.hints.end());
  out.log_probs.assign(c.log_probs.begin(), c.log_probs.end());
  out.values.assign(c.values.begin(), c.values.end());
  out.rewards.assign(c.rewards.begin(), c.rewards.end());
  out.dones.resize(c.dones.size());
  std::transform(c.dones.begin(), c.dones.end(), out.dones.begin(),
                 [](float d) { return static_cast<std::uint8_t>(d != 0.0F); });
  out.moves.assign(c.moves.begin(), c.moves.end());
  out.bootstrap_values.assign(c.bootstrap_values.begin(), c.bootstrap_values.end());
  out.episodes.resize(c.episodes.size());
  for (std::size_t i = 0; i < c.episodes.size(); ++i) {
    const rl::EpisodeStats& e = c.episodes[i];
    out.episodes[i] = {e.episode_return, static_cast<std::uint32_t>(e.length), e.final_exposure, e.success};
  }
}

void from_wire(const wire::TrajectoryChunk& c, rl::RolloutChunk& out) {
  const int obs_size = static_cast<int>(c.obs_channels * c.obs_height * c.obs_width);
  out.resize(static_cast<int>(c.num_steps), static_cast<int>(c.num_envs), obs_size);
  out.actor_id = c.actor_id;
  out.sequence = c.chunk_seq;
  out.policy_version = c.policy_version;
  try {
    wire::decode_observations(c.obs_encoding, c.observations, out.observations);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("from_wire: chunk {} of '{}': {}", c.chunk_seq, c.actor_id, e.what()));
  }
  std::copy(c.actions.begin(), c.actions.end(), out.actions.begin());
  out.hints.assign(c.hints.begin(), c.hints.end());
  std::copy(c.log_probs.begin(), c.log_probs.end(), out.log_probs.begin());
  std::copy(c.values.begin(), c.values.end(), out.values.begin());
  std::copy(c.rewards.begin(), c.rewards.end(), out.rewards.begin());
  std::transform(c.dones.begin(), c.dones.end(), out.dones.begin(),
                 [](std::uint8_t d) { return d != 0 ? 1.0F : 0.0F; });
  std::copy(c.moves.begin(), c.moves.end(), out.moves.begin());
  std::copy(c.bootstrap_values.begin(), c.bootstrap_values.end(), out.bootstrap_values.begin());
  out.episodes.resize(c.episodes.size());
  for (std::size_t i = 0; i < c.episodes.size(); ++i) {
    const wire::EpisodeStat& e = c.episodes[i];
    out.episodes[i] = {e.episode_return, static_cast<int>(e.length), e.final_exposure, e.success};
  }
}

void weights_to_wire(const rl::Policy& policy, std::uint64_t version, std::uint64_t learner_update,
                     wire::PolicyWeights& out) {
  const nn::ParameterStore& store = policy.parameters();
  out.version = version;
  out.learner_update = learner_update;
  out.model = kPolicyModelName;
  out.layout.resize(store.layout().size());
  out.params.clear();
  out.params.reserve(store.parameter_count());
  for (std::size_t i = 0; i < store.layout().size(); ++i) {
    const nn::ParameterInfo& info = store.layout()[i];
    out.layout[i].name = info.name;
    out.layout[i].shape.assign(info.shape.begin(), info.shape.end());
    const auto values = store.value(static_cast<int>(i));
    out.params.insert(out.params.end(), values.begin(), values.end());
  }
  out.checksum = wire::weights_checksum(out.params);
}

void load_wire_weights(const wire::PolicyWeights& w, rl::Policy& policy) {
  nn::ParameterStore& store = policy.parameters();
  if (w.model != kPolicyModelName) {
    throw std::invalid_argument(
        fmt::format("weights version {}: model '{}', expected '{}'", w.version, w.model, kPolicyModelName));
  }
  if (w.layout.size() != store.layout().size()) {
    throw std::invalid_argument(fmt::format("weights version {}: {} tensors, the policy has {} (different configs?)",
                                            w.version, w.layout.size(), store.layout().size()));
  }
  std::size_t offset = 0;
  for (std::size_t i = 0; i < w.layout.size(); ++i) {
    const nn::ParameterInfo& info = store.layout()[i];
    const wire::TensorLayout& t = w.layout[i];
    const std::vector<std::uint32_t> shape(info.shape.begin(), info.shape.end());
    if (t.name != info.name || t.shape != shape) {
      throw std::invalid_argument(
          fmt::format("weights version {}: tensor {} is '{}' [{}], the policy's is '{}' [{}] (different configs?)",
                      w.version, i, t.name, fmt::join(t.shape, ", "), info.name, fmt::join(info.shape, ", ")));
    }
    if (offset + info.size > w.params.size()) {
      throw std::invalid_argument(
          fmt::format("weights version {}: params end inside tensor '{}'", w.version, info.name));
    }
    const auto dst = store.value(static_cast<int>(i));
    std::copy_n(w.params.begin() + static_cast<std::ptrdiff_t>(offset), info.size, dst.begin());
    offset += info.size;
  }
  if (offset != w.params.size()) {
    throw std::invalid_argument(
        fmt::format("weights version {}: {} params, the layout needs {}", w.version, w.params.size(), offset));
  }
}

}  // namespace surveyor::learner
