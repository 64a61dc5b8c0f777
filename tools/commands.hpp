#pragma once
// Subcommand registry of the surveyor CLI. A subcommand file defines one `add_<name>_command` that
// declares its options on `app` and returns the function to run once parsing succeeded.
#include <functional>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace surveyor::tools {

using CommandRunner = std::function<int()>;

class CommandTable {
 public:
  void add(CLI::App* sub, CommandRunner run) { entries_.emplace_back(sub, std::move(run)); }
  // Runs the subcommand the user chose (CLI11 guarantees exactly one with require_subcommand(1)).
  int run_selected() const;

 private:
  std::vector<std::pair<CLI::App*, CommandRunner>> entries_;
};

void register_commands(CLI::App& app, CommandTable& table);

// One per subcommand file.
void add_maps_command(CLI::App& app, CommandTable& table);           // tools/cmd_maps.cpp
void add_eval_command(CLI::App& app, CommandTable& table);           // tools/cmd_eval.cpp
void add_tune_frontier_command(CLI::App& app, CommandTable& table);  // tools/cmd_tune_frontier.cpp
void add_goal_headroom_command(CLI::App& app, CommandTable& table);  // tools/cmd_goal_headroom.cpp
void add_goal_labels_command(CLI::App& app, CommandTable& table);    // tools/cmd_goal_headroom.cpp
void add_train_command(CLI::App& app, CommandTable& table);          // tools/cmd_train.cpp
void add_plot_curve_command(CLI::App& app, CommandTable& table);     // tools/cmd_plot.cpp
void add_launch_command(CLI::App& app, CommandTable& table);         // tools/cmd_launch.cpp
void add_monitor_command(CLI::App& app, CommandTable& table);        // tools/cmd_monitor.cpp
void add_predictor_commands(CLI::App& app, CommandTable& table);     // tools/cmd_predictor.cpp
void add_bench_command(CLI::App& app, CommandTable& table);          // tools/cmd_bench.cpp

}  // namespace surveyor::tools
