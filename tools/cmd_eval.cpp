#include "tools/commands.hpp"

namespace surveyor::tools {
void add_eval_command(CLI::App& /*app*/, CommandTable& /*table*/) {}
}  // namespace surveyor::tools
