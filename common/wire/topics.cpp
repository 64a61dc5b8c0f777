// The only file that sees the idlc-generated C structs (build-dds/proto/*.h).
#include "common/wire/topics.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "predict.h"
#include "status.h"
#include "trajectory.h"
#include "weights.h"

namespace surveyor::wire {

static_assert(static_cast<int>(ObservationEncoding::kRawU8) == surveyor_OBSERVATION_RAW_U8);
static_assert(static_cast<int>(ObservationEncoding::kPalette2Bit) == surveyor_OBSERVATION_PALETTE_2BIT);
static_assert(static_cast<int>(PredictStatus::kOk) == surveyor_PREDICT_OK);
static_assert(static_cast<int>(PredictStatus::kBadRequest) == surveyor_PREDICT_BAD_REQUEST);
static_assert(static_cast<int>(PredictStatus::kOverloaded) == surveyor_PREDICT_OVERLOADED);
static_assert(static_cast<int>(PredictStatus::kInternalError) == surveyor_PREDICT_INTERNAL_ERROR);

namespace {

std::uint32_t sequence_length(std::size_t size, const char* field) {
  if (size > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error(std::string("wire: field ") + field + " has " + std::to_string(size) +
                            " elements, more than a DDS sequence holds");
  }
  return static_cast<std::uint32_t>(size);
}

// Points a generated sequence at `data` without copying; _release = false so nobody frees it.
template <class Seq, class T>
void borrow(Seq& seq, const T* data, std::size_t size, const char* field) {
  seq._maximum = seq._length = sequence_length(size, field);
  seq._buffer = const_cast<T*>(data);  // dds_write only reads the sample
  seq._release = false;
}
template <class Seq, class T>
void borrow(Seq& seq, const std::vector<T>& values, const char* field) {
  borrow(seq, values.data(), values.size(), field);
}

char* borrow(const std::string& s) { return const_cast<char*>(s.c_str()); }

// Wire enums -> generated C enums: an out-of-range value is a caller bug, refused before it reaches DDS.
template <class CEnum, class Enum>
CEnum to_c_enum(Enum value, Enum last, const char* field) {
  if (static_cast<int>(value) > static_cast<int>(last)) {
    throw std::invalid_argument(std::string("wire: ") + field + " has unknown value " +
                                std::to_string(static_cast<int>(value)));
  }
  return static_cast<CEnum>(static_cast<int>(value));
}

// Generated C enums -> wire enums (uint8_t-based); values above 255 saturate, and the validators reject them.
template <class Enum, class CEnum>
Enum from_c_enum(CEnum value) {
  return static_cast<Enum>(std::min<std::uint32_t>(static_cast<std::uint32_t>(value), 255));
}

template <class T, class Seq>
void copy_out(const Seq& seq, std::vector<T>& out) {
  out.assign(seq._buffer, seq._buffer + seq._length);
}

void copy_out(const char* s, std::string& out) { out.assign(s != nullptr ? s : ""); }

}  // namespace

// ---- PolicyWeights ----
const dds_topic_descriptor_t& WeightsTopic::descriptor() { return surveyor_PolicyWeights_desc; }

dds_return_t WeightsTopic::encode(const Message& m, SampleVisitor visit, void* context) {
  std::vector<surveyor_TensorLayout> layout(m.layout.size());
  for (std::size_t i = 0; i < layout.size(); ++i) {
    layout[i].name = borrow(m.layout[i].name);
    borrow(layout[i].shape, m.layout[i].shape, "PolicyWeights.layout.shape");
  }
  surveyor_PolicyWeights s{};
  s.version = m.version;
  s.learner_update = m.learner_update;
  s.model = borrow(m.model);
  borrow(s.layout, layout, "PolicyWeights.layout");
  borrow(s.params, m.params, "PolicyWeights.params");
  s.checksum = m.checksum;
  return visit(&s, context);
}

void WeightsTopic::decode(const void* sample, Message& out) {
  const auto& s = *static_cast<const surveyor_PolicyWeights*>(sample);
  out.version = s.version;
  out.learner_update = s.learner_update;
  copy_out(s.model, out.model);
  out.layout.resize(s.layout._length);
  for (std::size_t i = 0; i < out.layout.size(); ++i) {
    copy_out(s.layout._buffer[i].name, out.layout[i].name);
    copy_out(s.layout._buffer[i].shape, out.layout[i].shape);
  }
  copy_out(s.params, out.params);
  out.checksum = s.checksum;
}

// ---- TrajectoryChunk ----
const dds_topic_descriptor_t& TrajectoryTopic::descriptor() { return surveyor_TrajectoryChunk_desc; }

dds_return_t TrajectoryTopic::encode(const Message& m, SampleVisitor visit, void* context) {
  std::vector<surveyor_EpisodeStat> episodes(m.episodes.size());
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    episodes[i] = {m.episodes[i].episode_return, m.episodes[i].length, m.episodes[i].final_exposure,
                   m.episodes[i].success};
  }
  surveyor_TrajectoryChunk s{};
  s.actor_id = borrow(m.actor_id);
  s.chunk_seq = m.chunk_seq;
  s.policy_version = m.policy_version;
  s.num_steps = m.num_steps;
  s.num_envs = m.num_envs;
  s.obs_channels = m.obs_channels;
  s.obs_height = m.obs_height;
  s.obs_width = m.obs_width;
  s.obs_encoding = to_c_enum<surveyor_ObservationEncoding>(m.obs_encoding, ObservationEncoding::kPalette2Bit,
                                                           "TrajectoryChunk.obs_encoding");
  borrow(s.observations, m.observations, "TrajectoryChunk.observations");
  borrow(s.actions, m.actions, "TrajectoryChunk.actions");
  borrow(s.hints, m.hints, "TrajectoryChunk.hints");
  borrow(s.log_probs, m.log_probs, "TrajectoryChunk.log_probs");
  borrow(s.values, m.values, "TrajectoryChunk.values");
  borrow(s.rewards, m.rewards, "TrajectoryChunk.rewards");
  borrow(s.dones, m.dones, "TrajectoryChunk.dones");
  borrow(s.moves, m.moves, "TrajectoryChunk.moves");
  borrow(s.bootstrap_values, m.bootstrap_values, "TrajectoryChunk.bootstrap_values");
  borrow(s.episodes, episodes, "TrajectoryChunk.episodes");
  return visit(&s, context);
}

void TrajectoryTopic::decode(const void* sample, Message& out) {
  const auto& s = *static_cast<const surveyor_TrajectoryChunk*>(sample);
  copy_out(s.actor_id, out.actor_id);
  out.chunk_seq = s.chunk_seq;
  out.policy_version = s.policy_version;
  out.num_steps = s.num_steps;
  out.num_envs = s.num_envs;
  out.obs_channels = s.obs_channels;
  out.obs_height = s.obs_height;
  out.obs_width = s.obs_width;
  out.obs_encoding = from_c_enum<ObservationEncoding>(s.obs_encoding);  // validate_chunk checks the range
  copy_out(s.observations, out.observations);
  copy_out(s.actions, out.actions);
  copy_out(s.hints, out.hints);
  copy_out(s.log_probs, out.log_probs);
  copy_out(s.values, out.values);
  copy_out(s.rewards, out.rewards);
  copy_out(s.dones, out.dones);
  copy_out(s.moves, out.moves);
  copy_out(s.bootstrap_values, out.bootstrap_values);
  out.episodes.resize(s.episodes._length);
  for (std::size_t i = 0; i < out.episodes.size(); ++i) {
    const surveyor_EpisodeStat& e = s.episodes._buffer[i];
    out.episodes[i] = {e.episode_return, e.length, e.final_exposure, e.success};
  }
}

// ---- LearnerStatus ----
const dds_topic_descriptor_t& LearnerStatusTopic::descriptor() { return surveyor_LearnerStatus_desc; }

dds_return_t LearnerStatusTopic::encode(const Message& m, SampleVisitor visit, void* context) {
  surveyor_LearnerStatus s{};
  s.run = borrow(m.run);
  s.update = m.update;
  s.env_steps = m.env_steps;
  s.policy_version = m.policy_version;
  s.policy_loss = m.policy_loss;
  s.value_loss = m.value_loss;
  s.entropy = m.entropy;
  s.approx_kl = m.approx_kl;
  s.clipfrac = m.clipfrac;
  s.explained_variance = m.explained_variance;
  s.steps_per_second = m.steps_per_second;
  s.policy_lag_min = m.policy_lag_min;
  s.policy_lag_mean = m.policy_lag_mean;
  s.policy_lag_max = m.policy_lag_max;
  s.actors_alive = m.actors_alive;
  s.chunks_accepted = m.chunks_accepted;
  s.chunks_dropped = m.chunks_dropped;
  s.chunks_rejected = m.chunks_rejected;
  s.total_updates = m.total_updates;
  s.episodes = m.episodes;
  s.episode_return_mean = m.episode_return_mean;
  s.success_rate = m.success_rate;
  return visit(&s, context);
}

void LearnerStatusTopic::decode(const void* sample, Message& out) {
  const auto& s = *static_cast<const surveyor_LearnerStatus*>(sample);
  copy_out(s.run, out.run);
  out.update = s.update;
  out.env_steps = s.env_steps;
  out.policy_version = s.policy_version;
  out.policy_loss = s.policy_loss;
  out.value_loss = s.value_loss;
  out.entropy = s.entropy;
  out.approx_kl = s.approx_kl;
  out.clipfrac = s.clipfrac;
  out.explained_variance = s.explained_variance;
  out.steps_per_second = s.steps_per_second;
  out.policy_lag_min = s.policy_lag_min;
  out.policy_lag_mean = s.policy_lag_mean;
  out.policy_lag_max = s.policy_lag_max;
  out.actors_alive = s.actors_alive;
  out.chunks_accepted = s.chunks_accepted;
  out.chunks_dropped = s.chunks_dropped;
  out.chunks_rejected = s.chunks_rejected;
  out.total_updates = s.total_updates;
  out.episodes = s.episodes;
  out.episode_return_mean = s.episode_return_mean;
  out.success_rate = s.success_rate;
}

// ---- ActorStatus ----
const dds_topic_descriptor_t& ActorStatusTopic::descriptor() { return surveyor_ActorStatus_desc; }

dds_return_t ActorStatusTopic::encode(const Message& m, SampleVisitor visit, void* context) {
  surveyor_ActorStatus s{};
  s.actor_id = borrow(m.actor_id);
  s.pid = m.pid;
  s.host = borrow(m.host);
  s.policy_version = m.policy_version;
  s.env_steps = m.env_steps;
  s.steps_per_second = m.steps_per_second;
  s.episodes = m.episodes;
  return visit(&s, context);
}

void ActorStatusTopic::decode(const void* sample, Message& out) {
  const auto& s = *static_cast<const surveyor_ActorStatus*>(sample);
  copy_out(s.actor_id, out.actor_id);
  out.pid = s.pid;
  copy_out(s.host, out.host);
  out.policy_version = s.policy_version;
  out.env_steps = s.env_steps;
  out.steps_per_second = s.steps_per_second;
  out.episodes = s.episodes;
}

// ---- PredictRequest ----
const dds_topic_descriptor_t& PredictRequestTopic::descriptor() { return surveyor_PredictRequest_desc; }

dds_return_t PredictRequestTopic::encode(const Message& m, SampleVisitor visit, void* context) {
  surveyor_PredictRequest s{};
  s.client_id = borrow(m.client_id);
  s.request_id = m.request_id;
  s.width = m.width;
  s.height = m.height;
  borrow(s.cells, m.cells, "PredictRequest.cells");
  return visit(&s, context);
}

void PredictRequestTopic::decode(const void* sample, Message& out) {
  const auto& s = *static_cast<const surveyor_PredictRequest*>(sample);
  copy_out(s.client_id, out.client_id);
  out.request_id = s.request_id;
  out.width = s.width;
  out.height = s.height;
  copy_out(s.cells, out.cells);
}

// ---- PredictReply ----
const dds_topic_descriptor_t& PredictReplyTopic::descriptor() { return surveyor_PredictReply_desc; }

dds_return_t PredictReplyTopic::encode(const Message& m, SampleVisitor visit, void* context) {
  surveyor_PredictReply s{};
  s.client_id = borrow(m.client_id);
  s.request_id = m.request_id;
  s.status = to_c_enum<surveyor_PredictStatus>(m.status, PredictStatus::kInternalError, "PredictReply.status");
  s.error = borrow(m.error);
  s.width = m.width;
  s.height = m.height;
  borrow(s.probabilities, m.probabilities, "PredictReply.probabilities");
  s.model_version = m.model_version;
  s.service_time_us = m.service_time_us;
  return visit(&s, context);
}

void PredictReplyTopic::decode(const void* sample, Message& out) {
  const auto& s = *static_cast<const surveyor_PredictReply*>(sample);
  copy_out(s.client_id, out.client_id);
  out.request_id = s.request_id;
  out.status = from_c_enum<PredictStatus>(s.status);
  copy_out(s.error, out.error);
  out.width = s.width;
  out.height = s.height;
  copy_out(s.probabilities, out.probabilities);
  out.model_version = s.model_version;
  out.service_time_us = s.service_time_us;
}

}  // namespace surveyor::wire
