#include "learner/distributed_learner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/dds/participant.hpp"
#include "common/dds/reader.hpp"
#include "common/dds/run_scope.hpp"
#include "common/dds/waitset.hpp"
#include "common/dds/writer.hpp"
#include "common/wire/topics.hpp"
#include "learner/checkpoint.hpp"
#include "learner/chunk_intake.hpp"
#include "learner/metrics_log.hpp"
#include "learner/policy_start.hpp"
#include "learner/ppo_learner.hpp"
#include "learner/wire_conversion.hpp"

namespace surveyor::learner {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<std::filesystem::path> periodic_checkpoints(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::is_directory(dir)) return out;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("update_") && name.ends_with(".safetensors")) out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());  // zero-padded numbers: lexical order is update order
  return out;
}

// Actors as the heartbeats show them: who is there, and who fell silent.
class ActorRoster {
 public:
  explicit ActorRoster(double timeout_seconds) : timeout_(timeout_seconds) {}

  void heard(const wire::ActorStatus& s) {
    auto [it, fresh] = actors_.try_emplace(s.actor_id);
    if (fresh || !it->second.alive)
      spdlog::info("actor '{}' joined (pid {} on {}, weights v{})", s.actor_id, s.pid, s.host, s.policy_version);
    it->second = {Clock::now(), true, s};
  }

  // An accepted chunk is as good a sign of life as a heartbeat (a fast run may train on an actor's chunks
  // before its first heartbeat arrives).
  void sent_chunk(const std::string& actor_id, std::uint64_t policy_version) {
    auto [it, fresh] = actors_.try_emplace(actor_id);
    if (fresh || !it->second.alive)
      spdlog::info("actor '{}' joined (first chunk, weights v{})", actor_id, policy_version);
    it->second.last = Clock::now();
    it->second.alive = true;
  }

  // Ages out silent actors; returns how many are alive, at most `alive_writers` (DDS liveliness sees a
  // SIGKILLed actor within the 2 s lease, the heartbeat age catches a hung one).
  std::uint32_t alive(std::uint32_t alive_writers) {
    std::uint32_t n = 0;
    for (auto& [id, a] : actors_) {
      if (a.alive && seconds_since(a.last) > timeout_) {
        a.alive = false;
        spdlog::warn("actor '{}' gone: no heartbeat for {:.1f}s", id, seconds_since(a.last));
      }
      n += a.alive ? 1U : 0U;
    }
    return std::min(n, alive_writers);
  }

 private:
  struct Entry {
    Clock::time_point last;
    bool alive = false;
    wire::ActorStatus status;
  };
  double timeout_;
  std::map<std::string, Entry> actors_;
};

}  // namespace

std::filesystem::path latest_checkpoint(const std::filesystem::path& dir) {
  const auto all = periodic_checkpoints(dir);
  return all.empty() ? std::filesystem::path{} : all.back();
}

DistributedLearnerResult run_distributed_learner(const DistributedLearnerOptions& options) {
  const RunConfig& rc = options.config;
  PpoConfig config = rc.ppo;
  validate(config);
  validate(rc.dist);
  const std::filesystem::path checkpoint_dir = options.run_dir / "checkpoints";
  std::filesystem::create_directories(checkpoint_dir);
  // A learner killed while writing a checkpoint leaves its temporary file (".update_N.safetensors.tmp.PID",
  // never renamed, so never taken for a checkpoint): remove such leftovers of earlier learners of this run.
  for (const auto& entry : std::filesystem::directory_iterator(checkpoint_dir)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(".update_") && name.find(".safetensors.tmp.") != std::string::npos) {
      spdlog::warn("removing {}: an unfinished checkpoint write", entry.path().string());
      std::filesystem::remove(entry.path());
    }
  }

  // The policy and its counters, fresh or from the checkpoint (as train_local does).
  std::unique_ptr<rl::Policy> policy;
  std::unique_ptr<nn::Adam> saved_optimizer;
  TrainingCounters counters;
  if (!options.resume_from.empty()) {
    LoadedPolicy loaded;
    try {
      loaded = load_policy_checkpoint(options.resume_from, config.threads);
    } catch (const std::exception& e) {  // e.g. std::bad_alloc from a garbage header: name the file
      const std::string what = e.what();
      if (what.find(options.resume_from.string()) != std::string::npos) throw;
      throw std::runtime_error(fmt::format("{}: not a valid checkpoint: {}", options.resume_from.string(), what));
    }
    if (!loaded.optimizer) {
      throw std::runtime_error(
          fmt::format("{}: no optimiser state (an exported policy cannot be resumed)", options.resume_from.string()));
    }
    if (loaded.info.config.obs_output != config.obs_output) {
      throw std::runtime_error(fmt::format("{}: checkpoint has obs_output {}, the config says {}",
                                           options.resume_from.string(), loaded.info.config.obs_output,
                                           config.obs_output));
    }
    policy = std::move(loaded.policy);
    saved_optimizer = std::move(loaded.optimizer);
    counters = loaded.info.counters;
    spdlog::info("resumed {} at update {} ({} env steps, weights v{})", options.resume_from.string(), counters.updates,
                 counters.env_steps, counters.policy_version);
  }

  // DDS: the participant first, so it is deleted last.
  dds::Participant participant;
  dds::RunScope run(participant, options.run);
  dds::Writer<wire::WeightsTopic> weights_writer(run, dds::weights_qos());
  const dds::TrajectoryLimits limits = trajectory_limits(rc);
  std::optional<dds::Reader<wire::TrajectoryTopic>> chunk_reader;
  chunk_reader.emplace(run, dds::trajectory_qos(limits));
  dds::Reader<wire::ActorStatusTopic> heartbeat_reader(run, dds::status_qos());
  dds::Writer<wire::LearnerStatusTopic> status_writer(run, dds::status_qos());
  dds::WaitSet waitset(participant);
  waitset.attach(chunk_reader->data_condition(), 1);
  waitset.attach(heartbeat_reader.data_condition(), 2);
  // The trajectory reader is deleted before anything else, also when an exception unwinds, and drained
  // first: while its history is full (a flood, or chunks that piled up during a long update), Cyclone 0.10's
  // receive thread retries the delivery every 10 ms and deleting any entity, this reader included, waits for
  // that thread (cyclonedds PR #161; Reader::close). If a writer keeps it full even so, the delete is left
  // stuck on its own thread and the process ends here: every later dds_delete would wait for ever, and
  // everything worth keeping (the final checkpoint, the logs) is written before this runs.
  auto close_chunk_reader = [&chunk_reader] {
    if (!chunk_reader) return;
    if (!chunk_reader->close({})) {
      spdlog::critical(
          "learner: deleting the trajectory reader did not finish within 5 s (a writer keeps its history full); "
          "exiting without a clean DDS shutdown (peers see this learner go when its lease expires)");
      spdlog::default_logger()->flush();
      std::fflush(nullptr);
      std::_Exit(0);
    }
    chunk_reader.reset();
  };
  struct DeleteFirst {
    decltype(close_chunk_reader)& close;
    ~DeleteFirst() { close(); }
  } delete_first{close_chunk_reader};

  // A fresh run starts as train_local's does (init_from, the imitation warm start or the random init). It
  // runs after the DDS entities exist: an imitation warm start takes minutes, and actors that see the
  // weights writer wait for the first weights instead of timing out on a learner that seems gone.
  if (!policy) {
    StartedPolicy started = start_policy(config, options.init_from, options.maps, checkpoint_dir, options.maps_label);
    policy = std::move(started.policy);
    counters.demonstration_steps = started.demonstration_steps;
  }
  PpoLearner learner(config, *policy, config.seed);
  if (saved_optimizer) {
    learner.restore_optimizer(*saved_optimizer);
    learner.rng().set_state(counters.shuffle_rng);
  }

  wire::PolicyWeights weights;
  auto publish_weights = [&] {
    weights_to_wire(*policy, counters.policy_version, static_cast<std::uint64_t>(counters.updates), weights);
    weights_writer.publish(weights);
  };
  publish_weights();

  MetricsLog metrics(options.run_dir / "metrics.jsonl");
  std::ofstream dist_log(options.run_dir / "distributed.jsonl", std::ios::app);
  if (!dist_log)
    throw std::runtime_error(
        fmt::format("{}: cannot open for appending", (options.run_dir / "distributed.jsonl").string()));
  const std::int64_t total_updates = config.num_updates();
  const auto batch_size = static_cast<std::size_t>(config.batch_size());
  spdlog::info("learner of run '{}': batch {} transitions, {} updates, max policy lag {}, config: {}", options.run,
               batch_size, total_updates, rc.dist.max_policy_lag, describe(rc));

  std::vector<std::filesystem::path> kept = periodic_checkpoints(checkpoint_dir);
  DistributedLearnerResult result;
  auto save = [&] {
    const auto path = checkpoint_dir / fmt::format("update_{:07d}.safetensors", counters.updates);
    counters.shuffle_rng = learner.rng().state();
    save_policy_checkpoint(path, *policy, &learner.optimizer(),
                           PolicyCheckpoint{config, counters, options.maps_label, {}});
    if (std::find(kept.begin(), kept.end(), path) == kept.end()) kept.push_back(path);
    while (static_cast<int>(kept.size()) > std::max(1, config.keep_checkpoints)) {
      std::filesystem::remove(kept.front());
      kept.erase(kept.begin());
    }
    result.final_checkpoint = path;
    spdlog::info("checkpoint {} (update {}, {} env steps)", path.string(), counters.updates, counters.env_steps);
  };

  ChunkIntake intake(chunk_limits(config), static_cast<std::uint64_t>(rc.dist.max_policy_lag));
  ActorRoster roster(rc.dist.actor_timeout_seconds);
  EpisodeWindow window(200);
  std::uint64_t episodes = 0;
  std::vector<wire::TrajectoryChunk> pool;
  // Chunks taken off DDS but not yet offered to the intake, newest weights version first (arrival order
  // within a version). The learner empties its DDS reader every pass and right before each update, so the
  // reader's history never fills (a full one stalls Cyclone's receive thread for every topic: heartbeats,
  // acks). Batches take the freshest chunks: with more actors than one update needs, the surplus is the
  // oldest, which ages out (dropped as stale) instead of pushing the policy lag up. At most
  // trajectory_max_samples wait here; beyond that the oldest are dropped (counted).
  std::deque<wire::TrajectoryChunk> backlog;
  const auto backlog_limit = static_cast<std::size_t>(limits.max_samples);
  // Trimmed after every take, and at most two backlogs' worth taken per call: a writer that ignores the
  // actors' per-version cap (a flood) refills the reader as fast as it is emptied, and the untrimmed loop
  // "until the reader is empty" it replaces then ran for seconds holding every chunk (3,000 chunks, RSS
  // 1.7 GB after 8 s, no update: bench/transport_bench.cpp flood, docs/BENCHMARKS.md).
  auto drain = [&] {
    std::size_t taken = 0;
    for (;;) {
      const std::size_t n = chunk_reader->take_into(pool, 32);
      for (std::size_t i = 0; i < n; ++i) backlog.push_back(std::move(pool[i]));
      taken += n;
      if (n > 0) {
        std::stable_sort(backlog.begin(), backlog.end(),
                         [](const wire::TrajectoryChunk& x, const wire::TrajectoryChunk& y) {
                           return x.policy_version > y.policy_version;
                         });
        while (backlog.size() > backlog_limit) {
          backlog.pop_back();
          intake.drop_unoffered();
        }
      }
      if (n < 32 || taken >= 2 * backlog_limit) break;
    }
  };
  std::vector<rl::RolloutChunk> batch;
  std::size_t batch_chunks = 0;
  std::size_t batch_transitions = 0;
  wire::LearnerStatus status;
  status.run = options.run;
  status.total_updates = static_cast<std::uint64_t>(total_updates);
  const std::int64_t start_updates = counters.updates;
  const std::int64_t start_env_steps = counters.env_steps;
  const auto start_time = Clock::now();
  auto last_status = Clock::now();
  auto last_log = Clock::now() - std::chrono::hours(1);
  double sps = 0.0;

  auto fill_status = [&](std::uint32_t alive) {
    status.update = static_cast<std::uint64_t>(counters.updates);
    status.env_steps = static_cast<std::uint64_t>(counters.env_steps);
    status.policy_version = counters.policy_version;
    status.steps_per_second = static_cast<float>(sps);
    status.actors_alive = alive;
    status.chunks_accepted = intake.accepted();
    status.chunks_dropped = intake.dropped();
    status.chunks_rejected = intake.rejects().total();
    status.episodes = episodes;
    status.episode_return_mean = window.empty() ? 0.0F : static_cast<float>(window.mean_return());
    status.success_rate = window.empty() ? 0.0F : static_cast<float>(window.success_rate());
  };
  auto stop_requested = [&] { return options.stop != nullptr && options.stop->load(); };

  while (counters.updates < total_updates && !stop_requested()) {
    if (options.stop_after_updates >= 0 && counters.updates - start_updates >= options.stop_after_updates) break;
    // Take chunks one at a time until the batch is full: what is not taken stays in DDS, bounded, and
    // pushes back on the actors.
    if (batch_transitions < batch_size) {
      if (backlog.empty()) (void)waitset.wait(std::chrono::milliseconds(100));
      drain();
      while (batch_transitions < batch_size && !backlog.empty()) {
        if (batch.size() == batch_chunks) batch.emplace_back();
        if (intake.offer(backlog.front(), counters.policy_version, batch[batch_chunks]) ==
            ChunkIntake::Outcome::kAccepted) {
          roster.sent_chunk(backlog.front().actor_id, backlog.front().policy_version);
          batch_transitions += batch[batch_chunks].transitions();
          ++batch_chunks;
        }
        backlog.pop_front();
      }
    }
    for (const auto& hb : heartbeat_reader.take_all()) roster.heard(hb);
    const std::uint32_t alive = roster.alive(heartbeat_reader.alive_writers());

    if (batch_transitions < batch_size) {
      if (seconds_since(last_status) >= rc.dist.status_seconds) {
        fill_status(alive);
        status_writer.publish(status);
        last_status = Clock::now();
      }
      continue;
    }

    // One PPO update on the batch. During it only chunks of the current version arrive, at most
    // chunks_per_batch per actor (the actors' cap), which the reader's per-actor limit holds.
    drain();
    const std::span<const rl::RolloutChunk> chunks(batch.data(), batch_chunks);
    // A stop during the update abandons it (the policy as before it), so the learner exits within one
    // minibatch and the final checkpoint is the last whole update; the batch is lost, as in a crash.
    const UpdateMetrics m = learner.update(chunks, counters.updates + 1, total_updates, stop_requested);
    if (m.abandoned) {
      spdlog::info("stop requested during update {}: abandoned it ({} chunks not trained on)", counters.updates + 1,
                   batch_chunks);
      break;
    }
    ++counters.updates;
    ++counters.policy_version;
    counters.env_steps += static_cast<std::int64_t>(batch_transitions);
    for (const auto& c : chunks) {
      for (const auto& e : c.episodes) window.add(e);
      episodes += c.episodes.size();
    }
    batch_chunks = 0;
    batch_transitions = 0;
    publish_weights();

    sps = static_cast<double>(counters.env_steps - start_env_steps) / std::max(seconds_since(start_time), 1e-9);
    metrics.write(counters.updates, counters.env_steps, m, window, sps);
    const LagHistogram lag = intake.take_update_lag();
    status.policy_loss = static_cast<float>(m.loss.pg_loss);
    status.value_loss = static_cast<float>(m.loss.v_loss);
    status.entropy = static_cast<float>(m.loss.entropy);
    status.approx_kl = static_cast<float>(m.loss.approx_kl);
    status.clipfrac = static_cast<float>(m.loss.clipfrac);
    status.explained_variance = std::isfinite(m.explained_variance) ? static_cast<float>(m.explained_variance) : 0.0F;
    status.policy_lag_min = static_cast<float>(lag.min());
    status.policy_lag_mean = static_cast<float>(lag.mean());
    status.policy_lag_max = static_cast<float>(lag.max());
    fill_status(alive);
    status_writer.publish(status);
    last_status = Clock::now();
    dist_log << nlohmann::json{{"update", counters.updates},
                               {"env_steps", counters.env_steps},
                               {"policy_version", counters.policy_version},
                               {"chunks", chunks.size()},
                               {"policy_lag/histogram", lag.counts},
                               {"policy_lag/mean", lag.mean()},
                               {"policy_lag/max", lag.max()},
                               {"chunks/accepted", intake.accepted()},
                               {"chunks/dropped", intake.dropped()},
                               {"chunks/rejected", intake.rejects().total()},
                               {"actors_alive", alive},
                               {"charts/SPS", sps}}
                    .dump()
             << '\n'
             << std::flush;
    if (seconds_since(last_log) >= config.log_every_seconds || counters.updates == total_updates) {
      last_log = Clock::now();
      const double eta =
          static_cast<double>(total_updates - counters.updates) * static_cast<double>(batch_size) / std::max(sps, 1e-9);
      fmt::print(stderr,
                 "[learner] update {}/{}  env steps {}  {:.0f} steps/s  actors {}  lag mean {:.2f} max {}  dropped {}  "
                 "rejected {}  "
                 "episodes {}  return {:.1f}  success {:.1f}%  kl {:.4f}  clip {:.3f}  eta {:.0f}s\n",
                 counters.updates, total_updates, counters.env_steps, sps, alive, lag.mean(), lag.max(),
                 intake.dropped(), intake.rejects().total(), window.total(), window.mean_return(),
                 100.0 * window.success_rate(), m.loss.approx_kl, m.loss.clipfrac, eta);
    }
    if (config.checkpoint_every > 0 && counters.updates % config.checkpoint_every == 0) save();
  }
  result.stopped = stop_requested();
  if (result.final_checkpoint.empty() ||
      result.final_checkpoint.filename() != fmt::format("update_{:07d}.safetensors", counters.updates)) {
    save();
  }
  fill_status(roster.alive(heartbeat_reader.alive_writers()));
  status_writer.publish(status);
  result.updates = counters.updates;
  result.env_steps = counters.env_steps;
  spdlog::info(
      "learner done: {} updates, {} env steps, chunks accepted {} dropped {} rejected {} ({}), lag histogram [{}]",
      counters.updates, counters.env_steps, intake.accepted(), intake.dropped(), intake.rejects().total(),
      intake.rejects().summary(), fmt::join(intake.total_lag().counts, ", "));
  close_chunk_reader();  // no more chunks: actors see the reader go at once
  return result;
}

}  // namespace surveyor::learner
