// surveyor-actor: a rollout worker serving a surveyor-learner over DDS (actors/actor.hpp).
//   surveyor-actor --run NAME --maps FILE [--id ID] [--index I] [--config FILE] [--key=value ...]
// Needs CYCLONEDDS_URI. Exits 0 on SIGINT/SIGTERM or when the learner is gone (learner_timeout_seconds).
#include <unistd.h>

#include <string>

#include <fmt/format.h>
#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "actors/actor.hpp"
#include "common/maps/map_set.hpp"
#include "learner/stop_signal.hpp"

int main(int argc, char** argv) {
  using namespace surveyor;
  spdlog::cfg::load_env_levels();
  CLI::App app{"surveyor-actor: collects rollouts for a surveyor-learner over DDS"};
  std::string run = "default";
  std::string maps_file;
  std::string id;
  std::string config_file;
  std::uint64_t index = 0;
  std::int64_t max_chunks = -1;
  app.add_option("--run", run, "run name (the learner's DDS partition)")->capture_default_str();
  app.add_option("--maps", maps_file, "training map-set file")->required();
  app.add_option("--id", id, "actor id, unique in the run (default actor-<host>-<pid>)");
  app.add_option("--index", index, "actor number: selects its env and sampling seed")->capture_default_str();
  app.add_option("--config", config_file,
                 "YAML file of PPO and distributed config fields, the learner's (the last one given counts)")
      ->take_last();
  app.add_option("--max-chunks", max_chunks, "exit after this many chunks");
  app.allow_extras();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    actors::ActorOptions o;
    o.config = learner::load_run_config(config_file, app.remaining());
    o.run = run;
    o.maps = maps::read_nonempty_map_set(maps_file).maps;
    char host[256] = {};
    (void)::gethostname(host, sizeof host - 1);
    o.actor_id = id.empty() ? fmt::format("actor-{}-{}", host, ::getpid()) : id;
    o.seed = actors::actor_seed(o.config.ppo.seed, index);
    o.max_chunks = max_chunks;
    learner::install_stop_handlers();
    o.stop = &learner::stop_flag();
    const actors::ActorResult r = actors::run_actor(o);
    fmt::print("actor finished: chunks {} env_steps {} exit {}\n", r.chunks, r.env_steps,
               r.exit == actors::ActorExit::kLearnerGone ? "learner_gone" : "stopped");
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
