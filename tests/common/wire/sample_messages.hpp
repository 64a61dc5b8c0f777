#pragma once
// Small, valid, fully populated messages for tests: every field set to something distinguishable.
#include <cstdint>
#include <string>

#include "common/wire/checksum.hpp"
#include "common/wire/messages.hpp"
#include "common/wire/observation_codec.hpp"

namespace surveyor::wire::testing {

inline PolicyWeights sample_weights(std::uint64_t version = 3, std::size_t extra_params = 0) {
  PolicyWeights w;
  w.version = version;
  w.learner_update = version * 10;
  w.model = "nature_cnn";
  w.layout = {{"conv1.weight", {2, 1, 2, 2}},
              {"conv1.bias", {2}},
              {"fc.weight", {static_cast<std::uint32_t>(3 + extra_params)}}};
  const std::size_t n = 8 + 2 + 3 + extra_params;
  for (std::size_t i = 0; i < n; ++i)
    w.params.push_back(0.001F * static_cast<float>(i) - 0.5F + static_cast<float>(version));
  w.checksum = weights_checksum(w.params);
  return w;
}

// T x N steps of C x H x W observations, palette-encoded; obs_side sets H = W.
inline TrajectoryChunk sample_chunk(const std::string& actor, std::uint64_t seq, std::uint32_t steps = 4,
                                    std::uint32_t envs = 2, std::uint32_t obs_side = 8) {
  TrajectoryChunk c;
  c.actor_id = actor;
  c.chunk_seq = seq;
  c.policy_version = 7;
  c.num_steps = steps;
  c.num_envs = envs;
  c.obs_channels = 1;
  c.obs_height = obs_side;
  c.obs_width = obs_side;
  std::vector<std::uint8_t> cells(c.observation_cells());
  for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = kObservationPalette[(i * 7 + seq) % 4];
  EncodedObservations encoded = encode_observations(cells);
  c.obs_encoding = encoded.encoding;
  c.observations = std::move(encoded.bytes);
  const std::size_t n = c.transitions();
  for (std::size_t i = 0; i < n; ++i) {
    c.actions.push_back(static_cast<std::uint8_t>(i % kNumActions));
    c.log_probs.push_back(-0.1F * static_cast<float>(i % 5) - 0.01F);
    c.values.push_back(0.5F * static_cast<float>(i));
    c.rewards.push_back(i % 3 == 0 ? -1.0F : 2.5F);
    c.dones.push_back(i + 1 == n ? 1 : 0);
    c.moves.push_back(static_cast<std::uint16_t>(1 + i % 3));
  }
  for (std::uint32_t e = 0; e < envs; ++e) c.bootstrap_values.push_back(0.25F * static_cast<float>(e));
  c.episodes = {{12.5F, 400, 0.9F, true}, {-3.0F, 17, 0.2F, false}};
  return c;
}

inline LearnerStatus sample_learner_status(const std::string& run) {
  return {run,  12,   98304, 12, -0.01F, 0.5F, 1.9F, 0.012F, 0.08F, 0.6F, 4200.0F,
          0.0F, 0.4F, 2.0F,  2,  100,    3,    1,    500,    41,    7.5F, 0.25F};
}

inline ActorStatus sample_actor_status(const std::string& actor) {
  return {actor, 4242, "localhost", 11, 50000, 2100.0F, 37};
}

inline PredictRequest sample_predict_request(const std::string& client, std::uint64_t id) {
  PredictRequest r{client, id, 3, 2, {0, 15, 30, 255, 15, 0}};
  return r;
}

inline PredictReply sample_predict_reply(const std::string& client, std::uint64_t id) {
  return {client, id, PredictStatus::kOk, "", 3, 2, {0, 10, 128, 255, 3, 200}, 5, 870};
}

}  // namespace surveyor::wire::testing
