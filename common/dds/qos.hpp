#pragma once
// QoS objects and the presets for Surveyor's topics (docs/TRANSPORT.md explains each choice).
// Writer and reader of one topic use the same preset, so they always match.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string_view>

namespace surveyor::dds {

// Owns a dds_qos_t: created, used, deleted. Copyable (dds_copy_qos).
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;

  [[nodiscard]] dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

// std::chrono -> DDS nanoseconds; negative clamps to 0, anything past ~292 years is DDS_INFINITY.
[[nodiscard]] dds_duration_t to_dds(std::chrono::nanoseconds d);

// Writers assert liveliness automatically; a peer that stops (crash, SIGKILL, cable) is declared gone this
// long after its last message: its readers' matched/alive counts drop and it stops counting as an actor.
inline constexpr std::chrono::milliseconds kLivelinessLease{2000};

// Weights: reliable, transient-local, keep-last 1. A late-joining actor gets exactly the latest version at
// once; versions published faster than an actor reads them are overwritten, never queued.
[[nodiscard]] Qos weights_qos();

struct TrajectoryLimits {
  std::int32_t max_samples = 64;                      // chunks buffered in the learner's reader, all actors together
  std::int32_t max_samples_per_actor = 16;            // so one fast actor cannot fill the buffer alone
  std::chrono::milliseconds max_blocking_time{1000};  // a writer's publish() waits at most this for room
};

// Trajectories: reliable, keep-all, bounded by `limits` on both sides. When the learner does not take, its
// reader fills and stops accepting, the writer's unacknowledged history reaches the same limits (or
// Cyclone's WhcHigh bytes, whichever comes first) and publish() blocks, then times out: back-pressure,
// bounded memory, nothing silently lost. (Measured: with max_samples 4, an actor process blocks after 5-9
// chunks of 32 KB, far below WhcHigh's 8 MB.)
[[nodiscard]] Qos trajectory_qos(const TrajectoryLimits& limits = {});

// Status and heartbeats: reliable, volatile, keep-last 1 per key (actor id / run): a reader only ever wants
// the newest status of each peer.
[[nodiscard]] Qos status_qos();

// Predictor requests and replies: reliable, volatile, keep-last `depth` per client id; an overloaded service
// answers PREDICT_OVERLOADED rather than blocking its clients.
[[nodiscard]] Qos request_reply_qos(std::int32_t depth = 8);

// Publisher/subscriber QoS with one partition. Throws std::invalid_argument for names DDS would treat as
// a wildcard pattern or that are empty (see RunScope).
[[nodiscard]] Qos partition_qos(std::string_view partition);

}  // namespace surveyor::dds
