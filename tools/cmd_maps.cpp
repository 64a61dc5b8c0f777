// surveyor maps generate | import | export | stats | render: build, convert, inspect and draw map sets.
// Every bad value (unknown kind or format, non-positive count, missing file) throws; main logs it and exits 1.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/maps/generate.hpp"
#include "common/maps/import.hpp"
#include "common/maps/map_set.hpp"
#include "common/maps/render.hpp"
#include "common/maps/ros_map.hpp"
#include "common/maps/stats.hpp"
#include "tools/commands.hpp"

namespace surveyor::tools {
namespace {

namespace fs = std::filesystem;
using maps::MapSet;

struct GenerateArgs {
  std::string kind;        // d1 | d2
  int count = 0;           // maps to generate
  std::uint64_t seed = 0;  // see the seed policy in docs/DATA.md
  std::string out;         // map-set file to write
};

struct ImportArgs {
  std::string format;               // ros | png | dungeon | houseexpo
  std::vector<std::string> inputs;  // one map per input file
  std::string out;                  // map-set file to write
  double resolution = 0.25;         // houseexpo: metres per cell
  int downscale = 0;                // png / dungeon: pixels per cell side (0: 1 for png, 8 for dungeon)
};

struct ExportArgs {
  std::string file;    // map-set file
  int index = 0;       // which map
  std::string format;  // ros | png
  std::string out;     // the .yaml (ros; the .pgm goes beside it) or the .png
};

struct StatsArgs {
  std::string file;
  bool json = false;
};

struct RenderArgs {
  std::string file;
  std::string out;  // directory, created if missing
  int limit = 0;    // 0: every map
  int scale = 4;    // pixels per cell side
};

int run_generate(const GenerateArgs& a) {
  const maps::MapKind kind = maps::parse_map_kind(a.kind);
  if (a.count <= 0) throw std::runtime_error(fmt::format("--count {} must be positive", a.count));
  MapSet set;
  set.kind = std::string(maps::map_kind_name(kind));
  set.seed = a.seed;
  set.source = "generated";
  set.maps.reserve(static_cast<std::size_t>(a.count));
  for (int i = 0; i < a.count; ++i) {
    set.maps.push_back(maps::generate_map(kind, a.seed, i));
    if ((i + 1) % 5000 == 0 && i + 1 < a.count) spdlog::info("generated {}/{} maps", i + 1, a.count);
  }
  maps::write_map_set(a.out, set);
  spdlog::info("wrote {} {} maps (seed {}) to {} ({} bytes)", a.count, set.kind, a.seed, a.out, fs::file_size(a.out));
  return 0;
}

Map import_one(const ImportArgs& a, const std::string& input) {
  if (a.format == "ros") return maps::read_ros_map(input);
  if (a.format == "png") return maps::import_png(input, a.downscale > 0 ? a.downscale : 1);
  if (a.format == "dungeon") return maps::import_dungeon(input, a.downscale > 0 ? a.downscale : 8);
  return maps::import_houseexpo(input, a.resolution);
}

int run_import(const ImportArgs& a) {
  if (a.format != "ros" && a.format != "png" && a.format != "dungeon" && a.format != "houseexpo") {
    throw std::runtime_error(fmt::format("unknown --format '{}' (expected ros, png, dungeon or houseexpo)", a.format));
  }
  if (a.downscale < 0) throw std::runtime_error(fmt::format("--downscale {} must be positive", a.downscale));
  MapSet set;
  set.kind = "imported";
  set.source = a.format + ":";
  constexpr std::size_t kListedSources = 5;  // keep the header small for big imports
  for (std::size_t i = 0; i < a.inputs.size(); ++i) {
    set.maps.push_back(import_one(a, a.inputs[i]));
    if (i < kListedSources) set.source += (i == 0 ? " " : "; ") + a.inputs[i];
  }
  if (a.inputs.size() > kListedSources) set.source += fmt::format("; ... {} files in all", a.inputs.size());
  maps::write_map_set(a.out, set);
  spdlog::info("imported {} {} maps into {}", set.maps.size(), a.format, a.out);
  return 0;
}

const Map& map_at(const MapSet& set, int index, const std::string& file) {
  if (index < 0 || static_cast<std::size_t>(index) >= set.maps.size()) {
    throw std::runtime_error(fmt::format("{}: --index {} is outside 0..{}", file, index, set.maps.size() - 1));
  }
  return set.maps[static_cast<std::size_t>(index)];
}

int run_export(const ExportArgs& a) {
  if (a.format != "ros" && a.format != "png") {
    throw std::runtime_error(fmt::format("unknown --format '{}' (expected ros or png)", a.format));
  }
  const MapSet set = maps::read_map_set(a.file);
  const Map& map = map_at(set, a.index, a.file);
  if (a.format == "ros") {
    maps::write_ros_map(map, a.out);
  } else {
    maps::write_png(maps::render_map(map, 1), a.out);
  }
  spdlog::info("exported map {} ('{}') of {} to {}", a.index, map.name, a.file, a.out);
  return 0;
}

int run_stats(const StatsArgs& a) {
  const maps::MapSetStats stats = maps::compute_stats(maps::read_map_set(a.file));
  fmt::print("{}", a.json ? maps::format_stats_json(stats, a.file) : maps::format_stats_table(stats, a.file));
  return 0;
}

int run_render(const RenderArgs& a) {
  if (a.limit < 0) throw std::runtime_error(fmt::format("--limit {} must not be negative", a.limit));
  if (a.scale < 1 || a.scale > 64) throw std::runtime_error(fmt::format("--scale {} is outside 1..64", a.scale));
  const MapSet set = maps::read_map_set(a.file);
  std::error_code ec;
  fs::create_directories(a.out, ec);
  if (ec) throw std::runtime_error(fmt::format("{}: cannot create directory: {}", a.out, ec.message()));
  const std::size_t n = a.limit > 0 ? std::min(set.maps.size(), static_cast<std::size_t>(a.limit)) : set.maps.size();
  for (std::size_t i = 0; i < n; ++i) {
    // Names come from files and may hold path separators: the index alone keeps file names safe and sorted.
    maps::write_png(maps::render_map(set.maps[i], a.scale), fs::path(a.out) / fmt::format("{:05}.png", i));
  }
  spdlog::info("rendered {} maps of {} into {}", n, a.file, a.out);
  return 0;
}

}  // namespace

void add_maps_command(CLI::App& app, CommandTable& table) {
  CLI::App* maps_cmd = app.add_subcommand("maps", "Generate, import, export, inspect and render map sets");
  maps_cmd->require_subcommand(1);

  auto gen = std::make_shared<GenerateArgs>();
  CLI::App* g = maps_cmd->add_subcommand("generate", "Generate a D1 or D2 map set");
  g->add_option("--kind", gen->kind, "d1 (similar rectangular buildings) or d2 (diverse outlines)")->required();
  g->add_option("--count", gen->count, "number of maps")->required();
  g->add_option("--seed", gen->seed, "seed: 1-99 training, 100-199 tuning, 1000+ evaluation")->required();
  g->add_option("--out", gen->out, "map-set file to write")->required();
  table.add(g, [gen] { return run_generate(*gen); });

  auto imp = std::make_shared<ImportArgs>();
  CLI::App* i = maps_cmd->add_subcommand("import", "Import single maps from other formats into one map set");
  i->add_option("--format", imp->format, "ros (YAML + PGM), png, dungeon (DungeonMaps PNG) or houseexpo (JSON)")
      ->required();
  i->add_option("inputs", imp->inputs, "input files (the .yaml for ros)")->required();
  i->add_option("--out", imp->out, "map-set file to write")->required();
  i->add_option("--resolution", imp->resolution, "houseexpo: metres per cell")->capture_default_str();
  i->add_option("--downscale", imp->downscale, "png/dungeon: pixels per cell side (default 1 png, 8 dungeon)");
  table.add(i, [imp] { return run_import(*imp); });

  auto exp = std::make_shared<ExportArgs>();
  CLI::App* e = maps_cmd->add_subcommand("export", "Export one map as ROS map_server YAML + PGM or as PNG");
  e->add_option("file", exp->file, "map-set file")->required();
  e->add_option("--index", exp->index, "map index")->required();
  e->add_option("--format", exp->format, "ros or png")->required();
  e->add_option("--out", exp->out, "output .yaml (ros) or .png")->required();
  table.add(e, [exp] { return run_export(*exp); });

  auto st = std::make_shared<StatsArgs>();
  CLI::App* s = maps_cmd->add_subcommand("stats", "Print the paper's dataset characteristics table");
  s->add_option("file", st->file, "map-set file")->required();
  s->add_flag("--json", st->json, "print JSON instead of a table");
  table.add(s, [st] { return run_stats(*st); });

  auto ren = std::make_shared<RenderArgs>();
  CLI::App* r = maps_cmd->add_subcommand("render", "Draw maps as PNG files (free white, walls black, start blue)");
  r->add_option("file", ren->file, "map-set file")->required();
  r->add_option("--out", ren->out, "output directory")->required();
  r->add_option("--limit", ren->limit, "render only the first N maps (0: all)");
  r->add_option("--scale", ren->scale, "pixels per cell side")->capture_default_str();
  table.add(r, [ren] { return run_render(*ren); });
}

}  // namespace surveyor::tools
