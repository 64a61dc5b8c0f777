// surveyor-learner: the distributed PPO learner (learner/distributed_learner.hpp).
//   surveyor-learner --run NAME [--run-dir DIR] [--config FILE] [--resume | --resume-from FILE]
//                    [--init-from FILE] [--maps FILE] [--key=value ...]
// A fresh run starts as `train --local` does (learner/policy_start.hpp): from --init-from's weights, else with
// the imitation warm start on --maps when bc_steps > 0. With --resume, a checkpoint of the run wins over
// --init-from (so `launch` can restart a crashed learner with --resume whatever it started from).
// Needs CYCLONEDDS_URI (deploy/cyclonedds/loopback.xml on one machine). SIGINT/SIGTERM: checkpoint, exit 0.
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/maps/map_set.hpp"
#include "learner/distributed_learner.hpp"
#include "learner/stop_signal.hpp"

int main(int argc, char** argv) {
  using namespace surveyor;
  spdlog::cfg::load_env_levels();
  CLI::App app{"surveyor-learner: PPO on trajectory chunks from surveyor-actor processes over DDS"};
  std::string run = "default";
  std::string run_dir;
  std::string config_file;
  std::string resume_from;
  std::string init_from;
  std::string maps_file;
  std::string maps_label = "distributed actors";
  bool resume = false;
  bool help_config = false;
  std::int64_t stop_after = -1;
  app.add_option("--run", run, "run name (the DDS partition; actors must use the same)")->capture_default_str();
  app.add_option("--run-dir", run_dir, "folder for metrics and checkpoints (default runs/<run>)");
  app.add_option("--config", config_file, "YAML file of PPO and distributed config fields (the last one given counts)")
      ->take_last();
  app.add_flag("--resume", resume, "continue from the latest checkpoint in <run-dir>/checkpoints");
  app.add_option("--resume-from", resume_from, "continue from this checkpoint file");
  app.add_option("--init-from", init_from, "a fresh run starts from this policy checkpoint's weights");
  app.add_option("--maps", maps_file, "training map set, for the imitation warm start (needed when bc_steps > 0)");
  app.add_option("--maps-label", maps_label, "what the actors train on (stored in checkpoints)");
  app.add_option("--stop-after-updates", stop_after, "stop (with a checkpoint) after this many updates");
  app.add_flag("--help-config", help_config, "list every config field with its default");
  app.allow_extras();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (help_config) {
      learner::RunConfig c;
      ConfigTable table = learner::ppo_config_table(c.ppo);
      learner::add_distributed_fields(table, c.dist);
      fmt::print("config fields (--config FILE or --key=value):\n{}", table.help());
      return 0;
    }
    learner::DistributedLearnerOptions o;
    o.config = learner::load_run_config(config_file, app.remaining());
    o.run = run;
    o.run_dir = run_dir.empty() ? std::filesystem::path("runs") / run : std::filesystem::path(run_dir);
    o.maps_label = maps_label;
    o.stop_after_updates = stop_after;
    if (!resume_from.empty() && !init_from.empty())
      throw std::runtime_error("--resume-from and --init-from exclude each other");
    if (!init_from.empty() && !std::filesystem::exists(init_from))
      throw std::runtime_error(fmt::format("{}: no such checkpoint (--init-from)", init_from));
    if (!maps_file.empty()) o.maps = maps::read_nonempty_map_set(maps_file).maps;
    if (!resume_from.empty()) {
      if (!std::filesystem::exists(resume_from))
        throw std::runtime_error(fmt::format("{}: no such checkpoint", resume_from));
      o.resume_from = resume_from;
    } else if (resume) {
      o.resume_from = learner::latest_checkpoint(o.run_dir / "checkpoints");
      if (o.resume_from.empty()) {
        spdlog::warn("--resume: no checkpoint in {}; starting fresh", (o.run_dir / "checkpoints").string());
      }
    }
    if (o.resume_from.empty()) {
      o.init_from = init_from;  // start_policy refuses bc_steps > 0 without --maps
    } else if (!init_from.empty()) {
      spdlog::info("--init-from {} ignored: resuming {}", init_from, o.resume_from.string());
    }
    learner::install_stop_handlers();
    o.stop = &learner::stop_flag();
    const learner::DistributedLearnerResult r = learner::run_distributed_learner(o);
    fmt::print("learner finished: updates {} env_steps {} checkpoint {}{}\n", r.updates, r.env_steps,
               r.final_checkpoint.string(), r.stopped ? " (stopped by signal)" : "");
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
