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
  if (config.bc_steps <= 0 && config.bc_labels.empty()) return started;
  if (maps.empty()) {
    throw std::invalid_argument(fmt::format(
        "{}: the imitation warm start needs the training maps (surveyor-learner needs --maps FILE, or turn it off)",
        config.bc_labels.empty() ? fmt::format("bc_steps {}", config.bc_steps) : "bc_labels " + config.bc_labels));
  }
  const auto t0 = std::chrono::steady_clock::now();
  rl::Policy& policy = *started.policy;
  // The cloned policy alone, for comparison with what PPO makes of it.
  auto save_clone = [&](std::size_t states) {
    started.demonstration_steps = static_cast<std::int64_t>(states);
    TrainingCounters counters;
    counters.demonstration_steps = started.demonstration_steps;
    save_policy_checkpoint(checkpoint_dir / "imitation.safetensors", policy, nullptr,
                           PolicyCheckpoint{config, counters, maps_label, {}});
  };
  if (!config.bc_labels.empty()) {
    const Demonstrations demos = label_demonstrations(config, maps);
    spdlog::info("imitation warm start: {} goal-labelled states of {}, {} epochs", demos.size(), config.bc_labels,
                 config.bc_epochs);
    const ImitationMetrics im = train_imitation(config, demos, policy, config.seed);
    save_clone(demos.size());
    spdlog::info(
        "imitation: greedy vs the planner's decision {:+.2f} steps on the held-out states ({:+.2f} fitted), {:.0f}s",
        im.validation_gain, im.training_gain,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    return started;
  }
  spdlog::info("imitation warm start: {} env steps of frontier-planner demonstrations, {} epochs", config.bc_steps,
               config.bc_epochs);
  Demonstrations demos = collect_demonstrations(config, maps, config.seed ^ 0xDE305ULL);
  ImitationMetrics im = train_imitation(config, demos, policy, config.seed);
  for (int round = 1; round <= config.bc_dagger_rounds; ++round) {
    const std::uint64_t dagger_seed = config.seed ^ (std::uint64_t{0xDA66E7} + static_cast<std::uint64_t>(round));
    append(demos, collect_demonstrations(config, maps, dagger_seed, &policy));
    spdlog::info("DAgger round {}/{}: refitting on {} labelled states", round, config.bc_dagger_rounds, demos.size());
    im = train_imitation(config, demos, policy, config.seed + static_cast<std::uint64_t>(round));
  }
  save_clone(demos.size());
  spdlog::info("imitation: {} demonstrations ({} episodes, {:.1f}% reached the target), agreement {:.1f}%, {:.0f}s",
               demos.size(), demos.episodes, demos.episodes > 0 ? 100.0 * demos.successes / demos.episodes : 0.0,
               100.0 * im.accuracy, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return started;
}

}  // namespace surveyor::learner
