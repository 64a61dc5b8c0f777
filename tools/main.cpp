// surveyor: the command-line front end (maps, eval, train, ...). Each subcommand lives in its own file
// and registers itself here; main only parses, dispatches and turns exceptions into a non-zero exit.
#include <spdlog/cfg/env.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "tools/commands.hpp"

int main(int argc, char** argv) {
  spdlog::cfg::load_env_levels();  // SPDLOG_LEVEL=debug etc.
  CLI::App app{"Surveyor: train, evaluate and serve agents that map unknown buildings fast"};
  app.require_subcommand(1);
  surveyor::tools::CommandTable commands;
  surveyor::tools::register_commands(app, commands);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return commands.run_selected();
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
