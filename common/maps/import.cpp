// PNG and DungeonMaps importers: classify pixels, merge blocks, find the start marker, normalise.
#include "common/maps/import.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "common/maps/occupancy.hpp"
#include "common/maps/render.hpp"

namespace surveyor::maps {
namespace {

struct PixelClasses {
  int width = 0;
  int height = 0;
  std::vector<CellClass> cls;       // [height * width]
  std::vector<std::uint8_t> start;  // [height * width], 1 = start marker (also free)
};

// Merges downscale x downscale pixel blocks into cells (the rule documented in import.hpp).
Occupancy downscale_pixels(const PixelClasses& px, int k, const std::string& source) {
  if (k < 1 || k > 64) throw std::runtime_error(fmt::format("{}: downscale {} is outside 1..64", source, k));
  Occupancy occ;
  occ.width = (px.width + k - 1) / k;
  occ.height = (px.height + k - 1) / k;
  if (occ.width > kMaxMapSide || occ.height > kMaxMapSide) {
    throw std::runtime_error(
        fmt::format("{}: {}x{} cells exceed {} per side; downscale more", source, occ.width, occ.height, kMaxMapSide));
  }
  occ.cells.resize(static_cast<std::size_t>(occ.width) * static_cast<std::size_t>(occ.height));
  long long start_x = 0, start_y = 0, start_n = 0;
  for (int cy = 0; cy < occ.height; ++cy) {
    for (int cx = 0; cx < occ.width; ++cx) {
      int counts[3] = {0, 0, 0};
      for (int y = cy * k; y < std::min(px.height, (cy + 1) * k); ++y) {
        for (int x = cx * k; x < std::min(px.width, (cx + 1) * k); ++x) {
          const auto i = static_cast<std::size_t>(y) * static_cast<std::size_t>(px.width) + static_cast<std::size_t>(x);
          ++counts[static_cast<int>(px.cls[i])];
          if (px.start[i] != 0) {
            start_x += x;
            start_y += y;
            ++start_n;
          }
        }
      }
      const int total = counts[0] + counts[1] + counts[2];
      const CellClass c = 2 * counts[0] >= total   ? CellClass::kFree
                          : counts[1] >= counts[2] ? CellClass::kWall
                                                   : CellClass::kOutside;
      occ.cells[static_cast<std::size_t>(cy * occ.width + cx)] = c;
    }
  }
  if (start_n > 0) {
    // The centroid pixel, then its cell; integer division keeps this exact.
    occ.start = Cell{static_cast<int>(start_x / start_n) / k, static_cast<int>(start_y / start_n) / k};
  }
  return occ;
}

PixelClasses classes_of(const RgbImage& image) {
  PixelClasses px{image.width, image.height, {}, {}};
  const auto n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  px.cls.resize(n);
  px.start.assign(n, 0);
  return px;
}

}  // namespace

Map import_png(const std::filesystem::path& path, int downscale) {
  return import_png_image(read_rgb_image(path), downscale, path.stem().string(), path.string());
}

Map import_dungeon(const std::filesystem::path& path, int downscale) {
  return import_dungeon_image(read_rgb_image(path), downscale, path.stem().string(), path.string());
}

Map import_png_image(const RgbImage& image, int downscale, std::string name, const std::string& source) {
  PixelClasses px = classes_of(image);
  for (std::size_t i = 0; i < px.cls.size(); ++i) {
    const int r = image.rgb[3 * i], g = image.rgb[3 * i + 1], b = image.rgb[3 * i + 2];
    if (b >= 192 && r <= 64 && g <= 64) {
      px.cls[i] = CellClass::kFree;
      px.start[i] = 1;
      continue;
    }
    const double lum = 0.299 * r + 0.587 * g + 0.114 * b;
    px.cls[i] = lum >= 192.0 ? CellClass::kFree : lum < 64.0 ? CellClass::kWall : CellClass::kOutside;
  }
  return building_from_occupancy(downscale_pixels(px, downscale, source), std::move(name), source);
}

Map import_dungeon_image(const RgbImage& image, int downscale, std::string name, const std::string& source) {
  PixelClasses px = classes_of(image);
  for (std::size_t i = 0; i < px.cls.size(); ++i) {
    const double lum = 0.2125 * image.rgb[3 * i] + 0.7154 * image.rgb[3 * i + 1] + 0.0721 * image.rgb[3 * i + 2];
    const int gray = static_cast<int>(lum);  // truncation, as the publishers' astype(int)
    px.start[i] = gray == 208 ? 1 : 0;
    px.cls[i] = gray > 150 ? CellClass::kFree : CellClass::kWall;
  }
  Occupancy occ = downscale_pixels(px, downscale, source);
  if (!occ.start) throw std::runtime_error(fmt::format("{}: no start marker (a block of gray level 208)", source));
  return building_from_occupancy(occ, std::move(name), source);
}

}  // namespace surveyor::maps
