#pragma once
// The paper's path figure: the building, the cells the agent never exposed tinted, the path in red from
// a blue start disc to a green end marker.
#include <filesystem>

#include "common/grid/map.hpp"
#include "common/planning/episode.hpp"

namespace surveyor::tools {

void write_path_figure(const Map& map, const planning::EpisodeRecord& episode, const std::filesystem::path& out,
                       int scale = 8);

}  // namespace surveyor::tools
