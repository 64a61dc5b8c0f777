#pragma once
// The messages Surveyor's processes exchange, as plain C++ values: one struct per DDS topic, mirroring
// proto/*.idl field for field. Nothing here knows DDS; conversion to and from the idlc-generated C structs
// lives in common/wire/topics.cpp, the only file that sees them.
//
// Per-step arrays of a TrajectoryChunk are time-major: element (t, n) is at index t * num_envs + n.
#include <cstdint>
#include <string>
#include <vector>

namespace surveyor::wire {

// One tensor inside PolicyWeights::params, in order.
struct TensorLayout {
  std::string name;                  // e.g. "conv1.weight"
  std::vector<std::uint32_t> shape;  // e.g. {32, 1, 8, 8}
  friend bool operator==(const TensorLayout&, const TensorLayout&) = default;
};

struct PolicyWeights {
  std::uint64_t version = 0;         // strictly increasing per run; 0 = untrained initial weights
  std::uint64_t learner_update = 0;  // PPO update that produced these weights
  std::string model;                 // architecture name, e.g. "nature_cnn"
  std::vector<TensorLayout> layout;  // sum of prod(shape) == params.size()
  std::vector<float> params;         // all tensors concatenated, row-major
  std::uint32_t checksum = 0;        // weights_checksum(params), see common/wire/checksum.hpp
  friend bool operator==(const PolicyWeights&, const PolicyWeights&) = default;
};

enum class ObservationEncoding : std::uint8_t {
  kRawU8 = 0,        // one byte per cell
  kPalette2Bit = 1,  // four cells per byte, cells only in {0, 15, 30, 255}
};

struct EpisodeStat {
  float episode_return = 0.0F;
  std::uint32_t length = 0;     // steps
  float final_exposure = 0.0F;  // exposed fraction of the building at the end, [0, 1]
  bool success = false;         // reached the exposure target within the step limit
  friend bool operator==(const EpisodeStat&, const EpisodeStat&) = default;
};

struct TrajectoryChunk {
  std::string actor_id;
  std::uint64_t chunk_seq = 0;       // per actor, +1 per chunk
  std::uint64_t policy_version = 0;  // PolicyWeights::version that chose these actions
  std::uint32_t num_steps = 0;       // T
  std::uint32_t num_envs = 0;        // N
  std::uint32_t obs_channels = 0;    // C
  std::uint32_t obs_height = 0;      // H
  std::uint32_t obs_width = 0;       // W
  ObservationEncoding obs_encoding = ObservationEncoding::kRawU8;
  std::vector<std::uint8_t> observations;  // T*N*C*H*W cells, encoded (common/wire/observation_codec.hpp)
  std::vector<std::uint8_t> actions;       // [T*N], each < kNumActions
  std::vector<std::uint8_t> hints;      // [T*N] the action prior's move (< kNumActions or kNoHint); empty without one
  std::vector<float> log_probs;         // [T*N]
  std::vector<float> values;            // [T*N]
  std::vector<float> rewards;           // [T*N]
  std::vector<std::uint8_t> dones;      // [T*N], 1 where the episode ended after the step
  std::vector<std::uint16_t> moves;     // [T*N], >= 1: the moves each step made (a goal decision's; 1 per move action)
  std::vector<float> bootstrap_values;  // [N], V of the state after the last step
  std::vector<EpisodeStat> episodes;    // episodes that ended inside the chunk
  friend bool operator==(const TrajectoryChunk&, const TrajectoryChunk&) = default;

  [[nodiscard]] std::size_t transitions() const { return std::size_t{num_steps} * num_envs; }
  [[nodiscard]] std::size_t observation_cells() const { return transitions() * obs_channels * obs_height * obs_width; }
};

// The agent's 8-neighbour moves (common/grid/moves.hpp); an action index must be below this.
inline constexpr std::uint8_t kNumActions = 8;
// A hint that adds no prior (rl::kNoHint): the planner had no move.
inline constexpr std::uint8_t kNoHint = 255;

struct LearnerStatus {
  std::string run;
  std::uint64_t update = 0;
  std::uint64_t env_steps = 0;
  std::uint64_t policy_version = 0;
  float policy_loss = 0.0F;
  float value_loss = 0.0F;
  float entropy = 0.0F;
  float approx_kl = 0.0F;
  float clipfrac = 0.0F;
  float explained_variance = 0.0F;
  float steps_per_second = 0.0F;
  float policy_lag_min = 0.0F;
  float policy_lag_mean = 0.0F;
  float policy_lag_max = 0.0F;
  std::uint32_t actors_alive = 0;
  std::uint64_t chunks_accepted = 0;
  std::uint64_t chunks_dropped = 0;   // valid but discarded (too old)
  std::uint64_t chunks_rejected = 0;  // failed validation
  std::uint64_t total_updates = 0;    // the run's update budget (for ETAs)
  std::uint64_t episodes = 0;         // episodes finished in accepted chunks
  float episode_return_mean = 0.0F;   // over the learner's recent-episode window
  float success_rate = 0.0F;          // same window, [0, 1]
  friend bool operator==(const LearnerStatus&, const LearnerStatus&) = default;
};

// Heartbeat, published every few hundred milliseconds by each actor.
struct ActorStatus {
  std::string actor_id;
  std::int32_t pid = 0;
  std::string host;
  std::uint64_t policy_version = 0;
  std::uint64_t env_steps = 0;
  float steps_per_second = 0.0F;
  std::uint64_t episodes = 0;
  friend bool operator==(const ActorStatus&, const ActorStatus&) = default;
};

struct PredictRequest {
  std::string client_id;
  std::uint64_t request_id = 0;  // per client, echoed in the reply
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> cells;  // [height * width] observation values {0, 15, 30, 255}
  friend bool operator==(const PredictRequest&, const PredictRequest&) = default;
};

enum class PredictStatus : std::uint8_t { kOk = 0, kBadRequest = 1, kOverloaded = 2, kInternalError = 3 };

struct PredictReply {
  std::string client_id;
  std::uint64_t request_id = 0;
  PredictStatus status = PredictStatus::kOk;
  std::string error;  // empty when status == kOk
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<std::uint8_t> probabilities;  // [height * width] P(obstacle) quantized as round(p * 255)
  std::uint64_t model_version = 0;
  std::uint32_t service_time_us = 0;  // dequeue to reply, inside the service
  friend bool operator==(const PredictReply&, const PredictReply&) = default;
};

// P(obstacle) <-> the octet carried in PredictReply::probabilities (max error 1/510).
[[nodiscard]] std::uint8_t quantize_probability(float p);
[[nodiscard]] float dequantize_probability(std::uint8_t q);

}  // namespace surveyor::wire
