#pragma once
// Importers for single maps from other sources; each returns a Map normalised by building_from_occupancy
// and throws std::runtime_error naming the file and the problem.
//
//  - png: the picture render_map / `maps export --format png` writes (also any similar floor plan): a
//    blue pixel (B >= 192, R and G <= 64) marks the start, luminance >= 192 is free, < 64 is a wall, the
//    rest is outside the building. `downscale` K merges K x K pixel blocks (majority, see below).
//  - dungeon: the DungeonMaps PNGs of Chen et al. 2019 (see /work/shared/data/dungeon_maps/README.md),
//    read the way their loader reads them: gray = 0.2125 R + 0.7154 G + 0.0721 B truncated (scikit-image's
//    rgb2gray), free when gray > 150, the start block is gray exactly 208 (free), everything else a wall.
//    Default downscale 8: the 640 x 480 images become 80 x 60 cells.
//  - houseexpo: a HouseExpo JSON file; `verts` is the free-space outline polygon in metres (optional
//    `bbox` {min, max} widens the raster extent). A cell is free when its centre is inside the polygon
//    (even-odd rule) at `resolution` metres per cell; the grid gets a two-cell margin so the outline's
//    walls and a one-cell outside ring fit. HouseExpo has no start: the default start is used.
//
// Downscaling rule (png, dungeon): a K x K block (partial at the right and bottom edges) is free when at
// least half its pixels are free; otherwise a wall when it has at least as many wall as outside pixels,
// else outside. The start is the cell holding the centroid of the start pixels and must come out free.
#include <filesystem>
#include <string>
#include <string_view>

#include "common/grid/map.hpp"
#include "common/maps/render.hpp"

namespace surveyor::maps {

[[nodiscard]] Map import_png(const std::filesystem::path& path, int downscale = 1);
[[nodiscard]] Map import_dungeon(const std::filesystem::path& path, int downscale = 8);
[[nodiscard]] Map import_houseexpo(const std::filesystem::path& path, double resolution);

// The same importers on data already in memory (decoded pixels, JSON text). `name` is the map's name
// (the file importers pass the file's stem; HouseExpo's `id` field wins over it); errors name `source`.
[[nodiscard]] Map import_png_image(const RgbImage& image, int downscale, std::string name, const std::string& source);
[[nodiscard]] Map import_dungeon_image(const RgbImage& image, int downscale, std::string name,
                                       const std::string& source);
[[nodiscard]] Map parse_houseexpo(std::string_view json, double resolution, std::string name,
                                  const std::string& source);

}  // namespace surveyor::maps
