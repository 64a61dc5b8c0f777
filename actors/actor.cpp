#include "actors/actor.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/writer.hpp"
#include "common/rl/rollout_worker.hpp"
#include "common/wire/topics.hpp"
#include "common/wire/validation.hpp"
#include "learner/checkpoint.hpp"
#include "learner/wire_conversion.hpp"

namespace surveyor::actors {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string host_name() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string("unknown");
}

}  // namespace

std::uint64_t actor_seed(std::uint64_t seed, std::uint64_t index) {
  // splitmix64 of (seed, index): distinct, well-mixed streams per actor.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

ActorResult run_actor(const ActorOptions& o) {
  const learner::RunConfig& rc = o.config;
  if (o.maps.empty()) throw std::invalid_argument("actor: no training maps");
  if (o.actor_id.empty()) throw std::invalid_argument("actor: empty actor id");
  const int envs = learner::actor_envs(rc);
  auto policy = learner::make_policy(rc.ppo, rc.dist.actor_threads);
  rl::RolloutWorker worker(o.actor_id, learner::vec_env_config(rc.ppo, envs, o.seed), o.maps, *policy, o.seed);

  dds::Participant participant;
  dds::RunScope run(participant, o.run);
  dds::Reader<wire::WeightsTopic> weights_reader(run, dds::weights_qos());
  dds::Writer<wire::TrajectoryTopic> chunk_writer(run, dds::trajectory_qos(learner::trajectory_limits(rc)));
  dds::Writer<wire::ActorStatusTopic> heartbeat_writer(run, dds::status_qos());
  dds::Reader<wire::LearnerStatusTopic> learner_status_reader(run, dds::status_qos());

  ActorResult result;
  wire::ActorStatus heartbeat{o.actor_id, static_cast<std::int32_t>(::getpid()), host_name(), 0, 0, 0.0F, 0};
  const auto start = Clock::now();
  auto last_heartbeat = Clock::now() - std::chrono::hours(1);
  auto learner_seen = Clock::now();  // start counts as "seen": the learner may come up after the actor
  bool have_weights = false;
  // Chunks sent with the weights loaded last. At most this actor's share of one learner batch per version:
  // an actor that runs further ahead of a busy learner only queues chunks that the learner drops as stale
  // (and takes CPU from the learner on a shared host); it waits for the next version instead. The share is
  // chunks_per_batch / the actors alive in the learner's last status (one chunk before the first status, the
  // whole batch when alone): with the whole batch per actor, 4 actors collected 4x what the learner trains on and
  // 72% of their chunks were dropped (docs/BENCHMARKS.md, "Distributed training"). When an actor dies the
  // learner's alive count falls within the liveliness lease and the others' share grows, so a batch always
  // fills. Any new weights sample starts a new count, also an older version (a resumed learner).
  const auto per_batch = static_cast<std::uint64_t>(learner::chunks_per_batch(rc));
  std::uint64_t actors_alive = 0;  // from LearnerStatus; 0 = not heard yet
  // Before the learner's first status (or while it counts no actor alive) an actor sends one chunk per
  // version, not a whole batch: start-up surplus would otherwise wait in the learner's backlog and fill a
  // later batch at a larger lag. The learner counts an actor alive on its heartbeat or first chunk, so the
  // share grows to chunks_per_batch / alive within a status period.
  auto per_version = [&] {
    return actors_alive == 0 ? std::uint64_t{1} : (per_batch + actors_alive - 1) / actors_alive;
  };
  std::uint64_t sent_with_version = 0;
  auto stop_requested = [&] { return o.stop != nullptr && o.stop->load(); };

  auto send_heartbeat = [&](bool force) {
    if (!force && seconds_since(last_heartbeat) < rc.dist.heartbeat_seconds) return;
    heartbeat.policy_version = result.last_version;
    heartbeat.env_steps = static_cast<std::uint64_t>(worker.env_steps());
    heartbeat.steps_per_second =
        static_cast<float>(static_cast<double>(worker.env_steps()) / std::max(seconds_since(start), 1e-9));
    (void)heartbeat_writer.try_publish(heartbeat);
    last_heartbeat = Clock::now();
  };
  // true while the learner is alive or was seen less than learner_timeout_seconds ago.
  auto learner_present = [&] {
    if (weights_reader.alive_writers() > 0) {
      learner_seen = Clock::now();
      return true;
    }
    return seconds_since(learner_seen) < rc.dist.learner_timeout_seconds;
  };
  auto take_weights = [&] {
    for (const wire::LearnerStatus& st : learner_status_reader.take_all()) actors_alive = st.actors_alive;
    for (const wire::PolicyWeights& w : weights_reader.take_all()) {
      if (auto bad = wire::validate_weights(w)) {
        spdlog::warn("actor '{}': ignored weights v{}: {} ({})", o.actor_id, w.version, wire::to_string(bad->reason),
                     bad->detail);
        continue;
      }
      learner::load_wire_weights(w, *policy);  // throws on a layout mismatch: a config error, fatal
      if (!have_weights)
        spdlog::info("actor '{}': got weights v{} (update {})", o.actor_id, w.version, w.learner_update);
      have_weights = true;
      sent_with_version = 0;
      result.last_version = w.version;
      ++result.weight_updates;
    }
  };

  spdlog::info("actor '{}' of run '{}': {} envs x {} steps per chunk, seed {}, {} maps", o.actor_id, o.run, envs,
               rc.ppo.num_steps, o.seed, o.maps.size());
  rl::RolloutChunk chunk;
  wire::TrajectoryChunk message;
  for (;;) {
    if (stop_requested() || (o.max_chunks >= 0 && result.chunks >= static_cast<std::uint64_t>(o.max_chunks))) break;
    take_weights();
    if (!learner_present()) {
      result.exit = ActorExit::kLearnerGone;
      break;
    }
    send_heartbeat(false);
    if (!have_weights || sent_with_version >= per_version()) {
      (void)weights_reader.wait_for_data(std::chrono::milliseconds(100));
      continue;
    }
    worker.collect(rc.ppo.num_steps, result.last_version, chunk);
    learner::to_wire(chunk, rc.ppo.obs_output, message);
    // Back-pressure: the learner is behind; keep the heartbeat going and give up if it is gone.
    bool sent = false;
    while (!(sent = chunk_writer.try_publish(message))) {
      send_heartbeat(false);
      if (stop_requested() || !learner_present()) break;
    }
    if (!sent) {
      if (!stop_requested()) result.exit = ActorExit::kLearnerGone;
      break;
    }
    ++result.chunks;
    ++sent_with_version;
    heartbeat.episodes += chunk.episodes.size();
    send_heartbeat(false);
  }
  result.env_steps = worker.env_steps();
  send_heartbeat(true);
  if (result.exit == ActorExit::kLearnerGone) {
    spdlog::warn("actor '{}': learner gone for more than {:.0f}s; exiting", o.actor_id,
                 rc.dist.learner_timeout_seconds);
  }
  spdlog::info("actor '{}' done: {} chunks, {} env steps, {} weight versions loaded (last v{})", o.actor_id,
               result.chunks, result.env_steps, result.weight_updates, result.last_version);
  return result;
}

}  // namespace surveyor::actors
