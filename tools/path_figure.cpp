#include "tools/path_figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "common/maps/render.hpp"
#include "common/sim/knowledge.hpp"

namespace surveyor::tools {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

void put(maps::RgbImage& img, int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  auto* p = &img.rgb[static_cast<std::size_t>((y * img.width + x) * 3)];
  p[0] = c[0];
  p[1] = c[1];
  p[2] = c[2];
}

void disc(maps::RgbImage& img, int cx, int cy, int r, Rgb c) {
  for (int y = -r; y <= r; ++y) {
    for (int x = -r; x <= r; ++x) {
      if (x * x + y * y <= r * r) put(img, cx + x, cy + y, c);
    }
  }
}

// A thick line between two pixel centres (the path moves one cell at a time, so segments are short).
void segment(maps::RgbImage& img, int x0, int y0, int x1, int y1, int half_width, Rgb c) {
  const int n = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
  for (int k = 0; k <= n; ++k) {
    const int x = n == 0 ? x0 : x0 + (x1 - x0) * k / n;
    const int y = n == 0 ? y0 : y0 + (y1 - y0) * k / n;
    disc(img, x, y, half_width, c);
  }
}

}  // namespace

void write_path_figure(const Map& map, const planning::EpisodeRecord& episode, const std::filesystem::path& out,
                       int scale) {
  maps::RgbImage img = maps::render_map(map, scale);
  // Building cells never exposed: light yellow, so what the agent missed is visible.
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      const auto i = static_cast<std::size_t>(map.index(x, y));
      if (i < episode.final_knowledge.size() && map.is_building(x, y) &&
          episode.final_knowledge[i] == sim::kUnknownValue) {
        maps::fill_cell(img, Cell{x, y}, scale, map.is_obstacle(x, y) ? Rgb{150, 140, 60} : Rgb{250, 240, 170});
      }
    }
  }
  auto centre = [scale](Cell c) { return std::array<int, 2>{c.x * scale + scale / 2, c.y * scale + scale / 2}; };
  const int half = std::max(1, scale / 6);
  for (std::size_t k = 1; k < episode.path.size(); ++k) {
    const auto a = centre(episode.path[k - 1]);
    const auto b = centre(episode.path[k]);
    segment(img, a[0], a[1], b[0], b[1], half, Rgb{220, 30, 30});
  }
  if (!episode.path.empty()) {
    const auto s = centre(episode.path.front());
    const auto e = centre(episode.path.back());
    disc(img, s[0], s[1], std::max(2, scale / 2), Rgb{30, 80, 230});
    disc(img, e[0], e[1], std::max(2, scale / 2), Rgb{20, 170, 40});
  }
  maps::write_png(img, out);
}

}  // namespace surveyor::tools
