#include "learner/policy_start.hpp"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "learner/checkpoint.hpp"
#include "learner/imitation.hpp"

namespace surveyor::learner {

StartedPolicy start_policy(const PpoConfig& config, const std::filesystem::path& init_from,
                           const std::vector<Map>& maps, const std::filesystem::path& checkpoint_dir,
                           const std::string& maps_label) {
  StartedPolicy started;
  started.policy = make_policy(config, config.threads);
  if (!init_from.empty()) {
    const LoadedPolicy source = load_policy_checkpoint(init_from, 1);
    warm_start_policy(*started.policy, *source.policy);
    spdlog::info("initialised from the weights of {} ({} env steps; imitation warm start skipped)", init_from.string(),
                 source.info.counters.env_steps);
    return started;
  }
  if (config.bc_steps <= 0) return started;
  if (maps.empty()) {
    throw std::invalid_argument(
        fmt::format("bc_steps {}: the imitation warm start needs the training maps (surveyor-learner needs --maps "
                    "FILE, or set bc_steps: 0)",
                    config.bc_steps));
  }
  const auto t0 = std::chrono::steady_clock::now();
  spdlog::info("imitation warm start: {} env steps of frontier-planner demonstrations, {} epochs", config.bc_steps,
               config.bc_epochs);
  rl::Policy& policy = *started.policy;
  Demonstrations demos = collect_demonstrations(config, maps, config.seed ^ 0xDE305ULL);
  ImitationMetrics im = train_imitation(config, demos, policy, config.seed);
  for (int round = 1; round <= config.bc_dagger_rounds; ++round) {
    const std::uint64_t dagger_seed = config.seed ^ (std::uint64_t{0xDA66E7} + static_cast<std::uint64_t>(round));
    append(demos, collect_demonstrations(config, maps, dagger_seed, &policy));
    spdlog::info("DAgger round {}/{}: refitting on {} labelled states", round, config.bc_dagger_rounds, demos.size());
    im = train_imitation(config, demos, policy, config.seed + static_cast<std::uint64_t>(round));
  }
  started.demonstration_steps = static_cast<std::int64_t>(demos.size());
  TrainingCounters counters;
  counters.demonstration_steps = started.demonstration_steps;
  save_policy_checkpoint(checkpoint_dir / "imitation.safetensors", policy, nullptr,
                         PolicyCheckpoint{config, counters, maps_label, {}});
  spdlog::info("imitation: {} demonstrations ({} episodes, {:.1f}% reached the target), agreement {:.1f}%, {:.0f}s",
               demos.size(), demos.episodes, demos.episodes > 0 ? 100.0 * demos.successes / demos.episodes : 0.0,
               100.0 * im.accuracy, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return started;
}

}  // namespace surveyor::learner
