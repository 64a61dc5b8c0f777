// surveyor maps ...: placeholder registration until common/maps lands (the maps issue fills this file).
#include "tools/commands.hpp"

namespace surveyor::tools {
void add_maps_command(CLI::App& /*app*/, CommandTable& /*table*/) {}
}  // namespace surveyor::tools
