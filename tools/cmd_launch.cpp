// surveyor launch --actors N [--run NAME] [--config FILE] [--predictor CKPT] [--key=value ...]: a local fleet
// on loopback. Starts surveyor-learner and N surveyor-actor processes (and with --predictor a surveyor-predictor
// serving CKPT in the run; one log file each under <run-dir>/logs/), shows the learner's progress from its
// status topic, restarts crashed actors and a crashed predictor (and a crashed learner, with --resume), and
// on Ctrl-C / SIGTERM stops everything: SIGTERM to every child (the learner checkpoints),
// SIGKILL after a grace period, every child reaped. Children also get PR_SET_PDEATHSIG, so not even a
// SIGKILLed launcher leaves orphans. With no --maps it trains on a generated d1 set.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/dds/run_scope.hpp"
#include "common/maps/generate.hpp"
#include "common/maps/map_set.hpp"
#include "common/predict/predictor.hpp"
#include "learner/distributed_config.hpp"
#include "learner/stop_signal.hpp"
#include "tools/commands.hpp"
#include "tools/run_status.hpp"
#include "tools/supervisor.hpp"

namespace surveyor::tools {
namespace {

struct LaunchOptions {
  int actors = 2;
  std::string run = "local";
  std::string run_dir;
  std::string config_file;
  std::string maps;
  std::string init_from;
  std::string predictor;  // a map predictor checkpoint served by surveyor-predictor in the run (empty: none)
  int maps_count = 200;
  std::uint64_t maps_seed = 1;
  bool resume = false;
  int max_restarts = 20;
  double progress_every = 2.0;
  double grace = 30.0;
};

std::filesystem::path self_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("launch: cannot read /proc/self/exe");
  return exe.parent_path();
}

// CYCLONEDDS_URI as given, else the repository's loopback config (never Cyclone's defaults).
void ensure_loopback_dds(const std::filesystem::path& bin_dir) {
  if (const char* uri = std::getenv("CYCLONEDDS_URI"); uri != nullptr && *uri != '\0') {
    spdlog::info("launch: CYCLONEDDS_URI={}", uri);
    return;
  }
  for (const auto& candidate :
       {bin_dir / "../../deploy/cyclonedds/loopback.xml", std::filesystem::path("deploy/cyclonedds/loopback.xml")}) {
    if (std::filesystem::exists(candidate)) {
      const std::string uri = "file://" + std::filesystem::canonical(candidate).string();
      ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
      spdlog::info("launch: CYCLONEDDS_URI unset; using {}", uri);
      return;
    }
  }
  throw std::runtime_error(
      "launch: CYCLONEDDS_URI is unset and deploy/cyclonedds/loopback.xml was not found; set CYCLONEDDS_URI");
}

int run_launch(CLI::App& cmd, const LaunchOptions& o) {
  if (o.actors < 1) throw std::invalid_argument(fmt::format("launch: --actors {} must be >= 1", o.actors));
  dds::check_run_name(o.run);
  learner::RunConfig config = learner::load_run_config(o.config_file, cmd.remaining());
  if (config.dist.actor_envs == 0) {
    // The same total number of envs as `train --local` with this config, split over the actors.
    if (config.ppo.num_envs % o.actors != 0) {
      spdlog::warn("launch: num_envs {} is not a multiple of --actors {}; each actor runs {} envs", config.ppo.num_envs,
                   o.actors, std::max(1, config.ppo.num_envs / o.actors));
    }
    config.dist.actor_envs = std::max(1, config.ppo.num_envs / o.actors);
  }
  const std::filesystem::path run_dir =
      o.run_dir.empty() ? std::filesystem::path("runs") / o.run : std::filesystem::path(o.run_dir);
  std::filesystem::create_directories(run_dir / "logs");
  const auto config_path = run_dir / "config.json";
  learner::save_run_config(config_path, config);

  std::filesystem::path maps_path = o.maps;
  if (maps_path.empty()) {
    maps_path = run_dir / "maps.mapset";
    if (!std::filesystem::exists(maps_path)) {
      maps::write_map_set(maps_path, maps::generate_map_set(maps::MapKind::kD1, o.maps_count, o.maps_seed));
    }
  }
  // Read here (once) so that a bad file fails naming it, not in every actor.
  const std::string maps_label = maps::describe_map_set(maps_path, maps::read_nonempty_map_set(maps_path));

  const std::filesystem::path bin_dir = self_dir();
  for (const char* exe : {"surveyor-learner", "surveyor-actor", "surveyor-predictor"}) {
    if (o.predictor.empty() && std::string_view(exe) == "surveyor-predictor") continue;
    if (!std::filesystem::exists(bin_dir / exe))
      throw std::runtime_error(fmt::format("launch: {} not found", (bin_dir / exe).string()));
  }
  // Loaded here (once) so that a bad checkpoint fails naming it, not in a restart loop of the service.
  if (!o.predictor.empty()) (void)predict::Predictor::load(o.predictor, 1);
  ensure_loopback_dds(bin_dir);

  Child learner("learner",
                {(bin_dir / "surveyor-learner").string(), "--run", o.run, "--run-dir", run_dir.string(), "--config",
                 config_path.string(), "--maps", maps_path.string(), "--maps-label", maps_label},
                run_dir / "logs" / "learner.log");
  if (o.resume) learner.argv().push_back("--resume");
  if (!o.init_from.empty()) {
    if (!std::filesystem::exists(o.init_from))
      throw std::runtime_error(fmt::format("launch: {}: no such checkpoint (--init-from)", o.init_from));
    learner.argv().insert(learner.argv().end(), {"--init-from", o.init_from});
  }
  std::vector<std::unique_ptr<Child>> actors;
  actors.reserve(static_cast<std::size_t>(o.actors));
  for (int i = 0; i < o.actors; ++i) {
    actors.push_back(std::make_unique<Child>(
        fmt::format("actor-{}", i),
        std::vector<std::string>{(bin_dir / "surveyor-actor").string(), "--run", o.run, "--maps", maps_path.string(),
                                 "--config", config_path.string(), "--id", fmt::format("actor-{}", i), "--index",
                                 std::to_string(i)},
        run_dir / "logs" / fmt::format("actor-{}.log", i)));
  }
  std::unique_ptr<Child> predictor;
  if (!o.predictor.empty()) {
    predictor = std::make_unique<Child>("predictor",
                                        std::vector<std::string>{(bin_dir / "surveyor-predictor").string(),
                                                                 "--checkpoint", o.predictor, "--run", o.run},
                                        run_dir / "logs" / "predictor.log");
  }
  std::vector<Child*> all{&learner};
  for (auto& a : actors) all.push_back(a.get());
  if (predictor) all.push_back(predictor.get());

  learner::install_stop_handlers();
  dds::Participant participant;
  RunStatusReader status(participant, o.run);
  fmt::print("launch: run '{}' in {}: learner + {} actors x {} envs{}, logs in {}\n", o.run, run_dir.string(), o.actors,
             config.dist.actor_envs,
             predictor ? fmt::format(" + surveyor-predictor serving {}", o.predictor) : std::string(),
             (run_dir / "logs").string());
  if (predictor) predictor->start();
  learner.start();
  for (auto& a : actors) a->start();

  using Clock = std::chrono::steady_clock;
  // Restarts a child that ended, 1 s later, up to --max-restarts times; true once it was given up on.
  const auto supervise = [&](Child& c) {
    if (auto st = c.reap()) {
      if (c.restarts >= o.max_restarts) {
        spdlog::error("launch: {} ended ({}) after {} restarts; not restarting it (see {})", c.name(),
                      describe_wait_status(*st), c.restarts, c.log().string());
        c.restart_at = Clock::time_point::max();
      } else {
        spdlog::warn("launch: {} ended ({}); restarting it in 1s (see {})", c.name(), describe_wait_status(*st),
                     c.log().string());
        c.restart_at = Clock::now() + std::chrono::seconds(1);
      }
    }
    if (!c.running() && c.restart_at != Clock::time_point::max() && Clock::now() >= c.restart_at) {
      ++c.restarts;
      c.start();
      spdlog::info("launch: restarted {} (pid {}, restart {})", c.name(), c.pid(), c.restarts);
    }
    return !c.running() && c.restart_at == Clock::time_point::max();
  };

  auto last_progress = Clock::now() - std::chrono::hours(1);
  std::optional<wire::LearnerStatus> latest;
  std::uint64_t printed_update = std::numeric_limits<std::uint64_t>::max();
  int exit_code = 0;
  while (!learner::stop_flag().load()) {
    for (auto& s : status.poll()) latest = s;
    if (latest && latest->update != printed_update &&
        std::chrono::duration<double>(Clock::now() - last_progress).count() >= o.progress_every) {
      last_progress = Clock::now();
      printed_update = latest->update;
      fmt::print("[{}] {}\n", o.run, format_status(*latest));
      std::fflush(stdout);
    }
    if (auto st = learner.reap()) {
      if (WIFEXITED(*st) && WEXITSTATUS(*st) == 0) {
        fmt::print("launch: learner finished; stopping the actors\n");
        break;
      }
      if (learner.restarts >= o.max_restarts) {
        spdlog::error("launch: learner ended ({}) and was restarted {} times; giving up (see {})",
                      describe_wait_status(*st), learner.restarts, learner.log().string());
        exit_code = 1;
        break;
      }
      spdlog::warn("launch: learner ended ({}); restarting it with --resume (see {})", describe_wait_status(*st),
                   learner.log().string());
      if (std::find(learner.argv().begin(), learner.argv().end(), "--resume") == learner.argv().end())
        learner.argv().push_back("--resume");
      ++learner.restarts;
      learner.start();
    }
    int gave_up = 0;
    for (auto& a : actors) gave_up += supervise(*a) ? 1 : 0;
    if (predictor) (void)supervise(*predictor);  // training goes on without it
    if (gave_up == o.actors) {
      spdlog::error("launch: every actor failed too often; stopping");
      exit_code = 1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (learner::stop_flag().load()) fmt::print("launch: stopping (signal); the learner writes a checkpoint\n");
  stop_all(all, std::chrono::milliseconds(static_cast<int>(o.grace * 1000)));
  for (auto& s : status.poll()) latest = s;
  if (latest) fmt::print("[{}] {}\n", o.run, format_status(*latest));
  fmt::print("launch: all processes stopped; checkpoints in {}\n", (run_dir / "checkpoints").string());
  return exit_code;
}

}  // namespace

void add_launch_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<LaunchOptions>();
  CLI::App* cmd =
      app.add_subcommand("launch", "train with a local fleet: surveyor-learner + N surveyor-actor over loopback DDS");
  cmd->add_option("--actors", o->actors, "number of actor processes")->capture_default_str();
  cmd->add_option("--run", o->run, "run name (DDS partition; runs never see each other)")->capture_default_str();
  cmd->add_option("--run-dir", o->run_dir, "folder for config, logs, metrics and checkpoints (default runs/<run>)");
  cmd->add_option("--config", o->config_file, "YAML file of PPO and distributed config fields");
  cmd->add_option("--maps", o->maps, "training map-set file (default: a generated d1 set in the run folder)");
  cmd->add_option("--maps-count", o->maps_count, "maps in the generated default set")->capture_default_str();
  cmd->add_option("--maps-seed", o->maps_seed, "seed of the generated default set")->capture_default_str();
  cmd->add_flag("--resume", o->resume, "the learner continues from the latest checkpoint in the run folder");
  cmd->add_option("--init-from", o->init_from,
                  "a fresh run's learner starts from this policy checkpoint's weights (a restart resumes instead)");
  cmd->add_option("--predictor", o->predictor,
                  "also run surveyor-predictor serving this map predictor checkpoint in the run (log: predictor.log)");
  cmd->add_option("--max-restarts", o->max_restarts, "restarts per process before giving up")->capture_default_str();
  cmd->add_option("--progress-every", o->progress_every, "seconds between progress lines")->capture_default_str();
  cmd->add_option("--grace", o->grace, "seconds children get after SIGTERM before SIGKILL")->capture_default_str();
  cmd->allow_extras();
  table.add(cmd, [o, cmd] { return run_launch(*cmd, *o); });
}

}  // namespace surveyor::tools
