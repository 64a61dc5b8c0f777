#include "tools/commands.hpp"

#include <stdexcept>

namespace surveyor::tools {

int CommandTable::run_selected() const {
  for (const auto& [sub, run] : entries_) {
    if (sub->parsed()) return run();
  }
  throw std::logic_error("no subcommand selected");
}

void register_commands(CLI::App& app, CommandTable& table) {
  add_maps_command(app, table);
  add_eval_command(app, table);
  add_tune_frontier_command(app, table);
  add_goal_headroom_command(app, table);
  add_goal_labels_command(app, table);
  add_train_command(app, table);
  add_plot_curve_command(app, table);
  add_launch_command(app, table);
  add_monitor_command(app, table);
  add_predictor_commands(app, table);
  add_bench_command(app, table);
}

}  // namespace surveyor::tools
