#include "common/maps/stats.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace surveyor::maps {
namespace {

struct Point {
  long long x, y;
};

long long cross(const Point& o, const Point& a, const Point& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain; returns the hull counter-clockwise (in x-right, y-down terms: clockwise on
// screen), without collinear points.
std::vector<Point> convex_hull(std::vector<Point> pts) {
  std::sort(pts.begin(), pts.end(), [](const Point& a, const Point& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  if (pts.size() < 3) return pts;
  std::vector<Point> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

bool inside_hull(const std::vector<Point>& hull, const Point& p) {
  if (hull.size() < 3) {  // a point or a segment: inside means on it
    const Point& a = hull.front();
    const Point& b = hull.back();
    return cross(a, b, p) == 0 && p.x >= std::min(a.x, b.x) && p.x <= std::max(a.x, b.x) && p.y >= std::min(a.y, b.y) &&
           p.y <= std::max(a.y, b.y);
  }
  for (std::size_t i = 0; i < hull.size(); ++i) {
    if (cross(hull[i], hull[(i + 1) % hull.size()], p) < 0) return false;
  }
  return true;
}

std::string thousands(double value) {
  const auto v = static_cast<long long>(std::llround(value));
  const std::string digits = std::to_string(v < 0 ? -v : v);
  std::string out = v < 0 ? "-" : "";
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string contour_label(const MapSetStats& s) {
  if (s.concave == 0) return fmt::format("Convex ({} of {})", s.convex, s.maps);
  if (s.convex == 0) return fmt::format("Concave ({} of {})", s.concave, s.maps);
  return fmt::format("Convex/Concave ({} convex, {} concave)", s.convex, s.concave);
}

}  // namespace

bool outline_convex(const Map& map) {
  // Only each row's outermost building cells can be hull vertices.
  std::vector<Point> extremes;
  for (int y = 0; y < map.height; ++y) {
    int lo = -1;
    int hi = -1;
    for (int x = 0; x < map.width; ++x) {
      if (!map.is_building(x, y)) continue;
      if (lo < 0) lo = x;
      hi = x;
    }
    if (lo < 0) continue;
    extremes.push_back(Point{lo, y});
    if (hi != lo) extremes.push_back(Point{hi, y});
  }
  if (extremes.empty()) return true;
  const std::vector<Point> hull = convex_hull(extremes);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      if (!map.is_building(x, y) && inside_hull(hull, Point{x, y})) return false;
    }
  }
  return true;
}

double wall_fraction(const Map& map) {
  const int cells = map.building_cells();
  return cells == 0 ? 0.0 : static_cast<double>(map.wall_cells()) / cells;
}

MapSetStats compute_stats(const MapSet& set) {
  MapSetStats s;
  s.kind = set.kind;
  s.seed = set.seed;
  s.source = set.source;
  s.maps = static_cast<int>(set.maps.size());
  double size_sum = 0, size_sq = 0, wall_sum = 0, wall_sq = 0;
  for (const Map& map : set.maps) {
    (outline_convex(map) ? s.convex : s.concave) += 1;
    const double size = map.building_cells();
    const double walls = wall_fraction(map);
    size_sum += size;
    size_sq += size * size;
    wall_sum += walls;
    wall_sq += walls * walls;
  }
  if (s.maps == 0) return s;
  const double n = s.maps;
  s.size_mean = size_sum / n;
  s.size_std = std::sqrt(std::max(0.0, size_sq / n - s.size_mean * s.size_mean));
  s.walls_mean = wall_sum / n;
  s.walls_std = std::sqrt(std::max(0.0, wall_sq / n - s.walls_mean * s.walls_mean));
  return s;
}

std::string format_stats_table(const MapSetStats& s, const std::string& title) {
  std::string out = fmt::format("Datasets characteristics: {}\n", title);
  out += fmt::format("maps: {}  kind: {}  seed: {}  source: {}\n\n", s.maps, s.kind, s.seed, s.source);
  out += fmt::format("| Map feature | {} |\n|---|---|\n", s.kind);
  out += fmt::format("| Contour | {} |\n", contour_label(s));
  out += fmt::format("| Size | {} ({}) cells |\n", thousands(s.size_mean), thousands(s.size_std));
  out += fmt::format("| %Walls | {:.2f}% ({:.2f}%) |\n", 100.0 * s.walls_mean, 100.0 * s.walls_std);
  return out;
}

std::string format_stats_json(const MapSetStats& s, const std::string& title) {
  const nlohmann::json j = {
      {"file", title},
      {"kind", s.kind},
      {"seed", s.seed},
      {"source", s.source},
      {"maps", s.maps},
      {"convex", s.convex},
      {"concave", s.concave},
      {"size_mean", s.size_mean},
      {"size_std", s.size_std},
      {"walls_mean", s.walls_mean},
      {"walls_std", s.walls_std},
  };
  return j.dump(2) + "\n";
}

}  // namespace surveyor::maps
