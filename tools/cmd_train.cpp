// surveyor train --local: one-process PPO training (every component but the transport).
//   surveyor train --local --maps train.mapset --target 0.98 [--config ppo.yaml] [--key=value ...]
// surveyor export-policy: a policy checkpoint without its optimiser state, for shipping and serving.
//   surveyor export-policy --checkpoint runs/x/checkpoints/latest.safetensors --out deploy/models/x.safetensors
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/maps/map_set.hpp"
#include "learner/checkpoint.hpp"
#include "learner/local_trainer.hpp"
#include "learner/stop_signal.hpp"
#include "tools/commands.hpp"

namespace surveyor::tools {
namespace {

struct TrainOptions {
  bool local = false;
  std::string maps;
  double target = -1.0;  // unset: keep the config's value
  std::string config_file;
  std::string run_dir = "runs/local";
  std::string resume;
  std::string init_from;
  std::int64_t stop_after_updates = -1;
  bool help_config = false;
};

int run_train(CLI::App& cmd, const TrainOptions& o) {
  learner::PpoConfig config;
  ConfigTable table = learner::ppo_config_table(config);
  if (o.help_config) {
    fmt::print("PPO config fields (set in --config FILE or as --key=value):\n{}", table.help());
    return 0;
  }
  // A resumed run continues with the checkpoint's config; --config and --key=value may still override
  // fields (typically total_env_steps, to extend the budget).
  if (!o.resume.empty()) config = learner::load_policy_checkpoint(o.resume, 1).info.config;
  if (!o.local)
    throw std::invalid_argument("train: only --local is implemented here; distributed training is surveyor launch");
  if (o.maps.empty()) throw std::invalid_argument("train: --maps FILE is required");
  if (!o.resume.empty() && !o.init_from.empty())
    throw std::invalid_argument("train: --resume and --init-from exclude each other");
  if (!o.config_file.empty()) table.load_file(o.config_file);
  for (const std::string& extra : cmd.remaining()) {
    if (extra.rfind("--", 0) != 0) throw std::invalid_argument(fmt::format("train: unexpected argument '{}'", extra));
    table.set_assignment(std::string_view(extra).substr(2));
  }
  if (o.target >= 0.0) config.target_exposure = o.target;
  learner::validate(config);
  maps::MapSet set = maps::read_nonempty_map_set(o.maps);
  learner::LocalTrainOptions options;
  options.config = config;
  options.maps_label = maps::describe_map_set(o.maps, set);
  options.maps = std::move(set.maps);
  options.run_dir = o.run_dir;
  options.resume_from = o.resume;
  options.init_from = o.init_from;
  options.stop_after_updates = o.stop_after_updates;
  // Ctrl-C / SIGTERM: stop within a minibatch and save what the last whole update left.
  learner::install_stop_handlers();
  options.stop = [] { return learner::stop_flag().load(); };
  const learner::LocalTrainResult result = learner::train_local(options);
  if (result.stopped) {
    fmt::print(
        stderr,
        "[train] stopped by a signal after {} updates; continue with: surveyor train --local --maps {} --resume {}\n",
        result.updates, o.maps, result.final_checkpoint.string());
  }
  return 0;
}

struct ExportOptions {
  std::string checkpoint;
  std::string out;
};

// Weights, config, counters and the run's labels are kept (eval --checkpoint needs nothing else); the Adam
// moments, two thirds of a training checkpoint, are dropped, so the export cannot be resumed.
int run_export_policy(const ExportOptions& o) {
  if (o.checkpoint.empty() || o.out.empty())
    throw std::invalid_argument("export-policy: --checkpoint FILE and --out FILE are required");
  const learner::LoadedPolicy loaded = learner::load_policy_checkpoint(o.checkpoint, 1);  // names a bad file
  if (std::filesystem::exists(o.out) && std::filesystem::equivalent(o.checkpoint, o.out))
    throw std::invalid_argument(fmt::format("export-policy: --out {} is the checkpoint itself", o.out));
  learner::save_policy_checkpoint(o.out, *loaded.policy, nullptr, loaded.info);
  fmt::print("wrote {} ({} bytes; {} has {}): weights, config and counters, no optimiser state\n", o.out,
             std::filesystem::file_size(o.out), o.checkpoint, std::filesystem::file_size(o.checkpoint));
  return 0;
}

}  // namespace

void add_train_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand("train", "train a PPO motion planner (--local: in this process)");
  cmd->add_flag("--local", o->local, "train in one process (every component but the transport)");
  cmd->add_option("--maps", o->maps, "training map-set file");
  cmd->add_option("--target", o->target, "target exposure in (0, 1] (overrides the config)");
  cmd->add_option("--config", o->config_file, "YAML file of PPO config fields");
  cmd->add_option("--run-dir", o->run_dir, "folder for metrics.jsonl and checkpoints/")->capture_default_str();
  cmd->add_option("--resume", o->resume, "continue from this checkpoint (counters, optimiser and RNG state)");
  cmd->add_option("--init-from", o->init_from,
                  "start a fresh run from this checkpoint's weights (a conv layer may gain input channels)");
  cmd->add_option("--stop-after-updates", o->stop_after_updates, "stop after this many updates (time-boxed runs)");
  cmd->add_flag("--help-config", o->help_config, "list every PPO config field with its default");
  cmd->allow_extras();
  table.add(cmd, [o, cmd] { return run_train(*cmd, *o); });

  auto e = std::make_shared<ExportOptions>();
  CLI::App* exp = app.add_subcommand("export-policy", "copy a policy checkpoint without its optimiser state (to ship)");
  exp->add_option("--checkpoint", e->checkpoint, "policy checkpoint (.safetensors) written by training");
  exp->add_option("--out", e->out, "file to write (not the checkpoint itself)");
  table.add(exp, [e] { return run_export_policy(*e); });
}

}  // namespace surveyor::tools
