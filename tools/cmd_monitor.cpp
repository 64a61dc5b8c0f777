// surveyor monitor --run NAME: a live console view of a distributed run from its status topics: one line
// per learner update (metrics, steps/s, policy lag, actors alive, ETA) and the actors' heartbeats every
// --actors-every seconds; --json FILE appends every status as a JSON line.
#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "learner/stop_signal.hpp"
#include "tools/commands.hpp"
#include "tools/run_status.hpp"

namespace surveyor::tools {
namespace {

struct MonitorOptions {
  std::string run = "default";
  std::string json;
  std::int64_t until_update = -1;
  double timeout = 0.0;  // 0 = wait forever for a first status
  double actors_every = 10.0;
};

int run_monitor(const MonitorOptions& o) {
  dds::check_run_name(o.run);
  std::ofstream json;
  if (!o.json.empty()) {
    json.open(o.json, std::ios::app);
    if (!json) throw std::runtime_error(fmt::format("{}: cannot open for appending", o.json));
  }
  dds::Participant participant;
  RunStatusReader reader(participant, o.run);
  learner::install_stop_handlers();
  const auto start = std::chrono::steady_clock::now();
  auto last_actors = start;
  bool seen = false;
  std::uint64_t last_update = 0;
  bool printed_any = false;
  fmt::print("monitoring run '{}' (Ctrl-C to stop)\n", o.run);
  while (!learner::stop_flag().load()) {
    for (const wire::LearnerStatus& s : reader.poll()) {
      seen = true;
      if (json.is_open()) json << status_json(s).dump() << '\n' << std::flush;
      if (!printed_any || s.update != last_update) {
        fmt::print("[{}] {}\n", o.run, format_status(s));
        std::fflush(stdout);
        printed_any = true;
        last_update = s.update;
      }
      if (o.until_update >= 0 && s.update >= static_cast<std::uint64_t>(o.until_update)) return 0;
      if (s.total_updates > 0 && s.update >= s.total_updates) {
        fmt::print("[{}] training finished\n", o.run);
        return 0;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    if (!seen && o.timeout > 0.0 && std::chrono::duration<double>(now - start).count() > o.timeout) {
      throw std::runtime_error(fmt::format("monitor: no learner status in run '{}' within {:.0f}s", o.run, o.timeout));
    }
    if (std::chrono::duration<double>(now - last_actors).count() >= o.actors_every && !reader.actors().empty()) {
      last_actors = now;
      for (const auto& [id, a] : reader.actors()) {
        fmt::print("[{}]   actor {} (pid {} on {}): weights v{}  env steps {}  {:.0f} steps/s  episodes {}\n", o.run,
                   id, a.pid, a.host, a.policy_version, a.env_steps, a.steps_per_second, a.episodes);
      }
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return 0;
}

}  // namespace

void add_monitor_command(CLI::App& app, CommandTable& table) {
  auto o = std::make_shared<MonitorOptions>();
  CLI::App* cmd = app.add_subcommand("monitor", "live view of a distributed training run (its DDS status topics)");
  cmd->add_option("--run", o->run, "run name")->capture_default_str();
  cmd->add_option("--json", o->json, "append every learner status to this JSON-lines file");
  cmd->add_option("--until-update", o->until_update, "exit once the learner reached this update");
  cmd->add_option("--timeout", o->timeout, "fail if no learner status arrives within this many seconds (0 = wait)");
  cmd->add_option("--actors-every", o->actors_every, "seconds between actor heartbeat summaries")
      ->capture_default_str();
  table.add(cmd, [o] { return run_monitor(*o); });
}

}  // namespace surveyor::tools
