#include "learner/local_trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "common/rl/rollout_worker.hpp"
#include "learner/checkpoint.hpp"
#include "learner/metrics_log.hpp"
#include "learner/policy_start.hpp"
#include "learner/ppo_learner.hpp"

namespace surveyor::learner {

LocalTrainResult train_local(const LocalTrainOptions& options) {
  PpoConfig config = options.config;
  validate(config);
  if (options.maps.empty()) throw std::invalid_argument("train: no training maps");
  const auto t0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(options.run_dir / "checkpoints");

  // The policy and its counters, fresh or from the checkpoint.
  std::unique_ptr<rl::Policy> policy;
  std::unique_ptr<nn::Adam> saved_optimizer;
  TrainingCounters counters;
  if (!options.resume_from.empty()) {
    LoadedPolicy loaded = load_policy_checkpoint(options.resume_from, config.threads);
    if (!loaded.optimizer) {
      throw std::runtime_error(
          fmt::format("{}: no optimiser state (an exported policy cannot be resumed)", options.resume_from.string()));
    }
    policy = std::move(loaded.policy);
    saved_optimizer = std::move(loaded.optimizer);
    counters = loaded.info.counters;
    config.total_env_steps = options.config.total_env_steps;  // the budget may be extended on resume
    spdlog::info("resumed {} at update {} ({} env steps)", options.resume_from.string(), counters.updates,
                 counters.env_steps);
  } else {
    StartedPolicy started =
        start_policy(config, options.init_from, options.maps, options.run_dir / "checkpoints", options.maps_label);
    policy = std::move(started.policy);
    counters.demonstration_steps = started.demonstration_steps;
  }
  rl::RolloutWorker worker("local", vec_env_config(config, config.num_envs, config.seed), options.maps, *policy,
                           config.seed);
  PpoLearner learner(config, *policy, config.seed);
  if (saved_optimizer) {
    learner.restore_optimizer(*saved_optimizer);
    worker.rng().set_state(counters.sampling_rng);
    learner.rng().set_state(counters.shuffle_rng);
    worker.envs().restore(counters.envs);
    worker.set_sequence(counters.chunk_sequence);
    worker.set_env_steps(counters.env_steps);
  }
  MetricsLog metrics(options.run_dir / "metrics.jsonl");
  spdlog::info("training on {} maps ({}), {} envs x {} steps per update, {} updates, config: {}", options.maps.size(),
               options.maps_label, config.num_envs, config.num_steps, config.num_updates(),
               ppo_config_table(config).describe());

  // The counters with the rollout worker's state now (before a collect, or after an update).
  auto current = [&] {
    TrainingCounters c = counters;
    c.sampling_rng = worker.rng().state();
    c.envs = worker.envs().snapshot();
    c.chunk_sequence = worker.sequence();
    c.env_steps = worker.env_steps();
    return c;
  };
  auto save = [&](const std::filesystem::path& path, TrainingCounters c) {
    c.shuffle_rng = learner.rng().state();
    save_policy_checkpoint(path, *policy, &learner.optimizer(), PolicyCheckpoint{config, c, options.maps_label, {}});
  };
  auto stop_requested = [&] { return options.stop && options.stop(); };

  LocalTrainResult result;
  rl::RolloutChunk chunk;
  EpisodeWindow window(200);
  auto last_log = std::chrono::steady_clock::now();
  const std::int64_t total_updates = config.num_updates();
  const std::int64_t start_updates = counters.updates;
  const auto start_time = std::chrono::steady_clock::now();
  // Periodic checkpoints already on disk (a resumed run) count against keep_checkpoints too.
  std::vector<std::filesystem::path> kept;
  for (const auto& entry : std::filesystem::directory_iterator(options.run_dir / "checkpoints")) {
    if (entry.path().filename().string().starts_with("update_")) kept.push_back(entry.path());
  }
  std::sort(kept.begin(), kept.end());
  std::optional<TrainingCounters> before_abandoned;  // the state to save when an update was abandoned
  while (counters.updates < total_updates) {
    if (options.stop_after_updates >= 0 && counters.updates - start_updates >= options.stop_after_updates) break;
    if (stop_requested()) {
      result.stopped = true;
      break;
    }
    TrainingCounters before = current();
    worker.collect(config.num_steps, counters.policy_version, chunk);
    const UpdateMetrics m = learner.update(std::span(&chunk, 1), counters.updates + 1, total_updates, stop_requested);
    if (m.abandoned) {
      result.stopped = true;
      before_abandoned = std::move(before);
      break;
    }
    ++counters.updates;
    ++counters.policy_version;
    counters.env_steps = worker.env_steps();
    for (const auto& e : chunk.episodes) window.add(e);

    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    const double sps =
        static_cast<double>(counters.env_steps - (start_updates * config.batch_size())) / std::max(elapsed, 1e-9);
    metrics.write(counters.updates, counters.env_steps, m, window, sps);
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_log).count() >=
            config.log_every_seconds ||
        counters.updates == total_updates) {
      last_log = std::chrono::steady_clock::now();
      const double eta =
          static_cast<double>(total_updates - counters.updates) * config.batch_size() / std::max(sps, 1e-9);
      fmt::print(stderr,
                 "[train] update {}/{}  env steps {}  {:.0f} steps/s  episodes {}  return {:.1f}  success {:.1f}%  "
                 "steps-to-target {:.1f}  kl {:.4f}  clip {:.3f}  ev {:.2f}  eta {:.0f}s\n",
                 counters.updates, total_updates, counters.env_steps, sps, window.total(), window.mean_return(),
                 100.0 * window.success_rate(), window.mean_success_length(), m.loss.approx_kl, m.loss.clipfrac,
                 m.explained_variance, eta);
    }
    if (config.checkpoint_every > 0 && counters.updates % config.checkpoint_every == 0) {
      const auto path = options.run_dir / "checkpoints" / fmt::format("update_{:07d}.safetensors", counters.updates);
      save(path, current());
      kept.push_back(path);
      while (static_cast<int>(kept.size()) > config.keep_checkpoints) {
        std::filesystem::remove(kept.front());
        kept.erase(kept.begin());
      }
    }
  }
  result.final_checkpoint = options.run_dir / "checkpoints" / "latest.safetensors";
  save(result.final_checkpoint, before_abandoned ? *before_abandoned : current());
  result.updates = counters.updates;
  result.env_steps = counters.env_steps;
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info("{}saved {} after {} updates, {} env steps, {:.0f}s", result.stopped ? "stopped: " : "",
               result.final_checkpoint.string(), result.updates, result.env_steps, result.wall_seconds);
  return result;
}

}  // namespace surveyor::learner
