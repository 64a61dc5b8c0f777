// HouseExpo JSON importer: rasterise the `verts` outline polygon (metres) at a given resolution.
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/maps/import.hpp"
#include "common/maps/occupancy.hpp"
#include "common/util/atomic_file.hpp"

namespace surveyor::maps {
namespace {

constexpr int kMargin = 2;  // cells around the polygon's extent: one for its walls, one outside ring

struct Point {
  double x, y;
};

Point point_of(const nlohmann::json& j, const std::string& source, const std::string& what) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    throw std::runtime_error(fmt::format("{}: {} is not an [x, y] pair of numbers", source, what));
  }
  const Point p{j[0].get<double>(), j[1].get<double>()};
  if (!std::isfinite(p.x) || !std::isfinite(p.y))
    throw std::runtime_error(fmt::format("{}: {} is not finite", source, what));
  return p;
}

// Even-odd rule: count polygon edges crossed by a ray from p towards +x.
bool inside(const std::vector<Point>& poly, Point p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point& a = poly[i];
    const Point& b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

}  // namespace

Map import_houseexpo(const std::filesystem::path& path, double resolution) {
  return parse_houseexpo(read_file(path), resolution, path.stem().string(), path.string());
}

Map parse_houseexpo(std::string_view json, double resolution, std::string name, const std::string& source) {
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::runtime_error(fmt::format("{}: resolution {} m/cell is not positive", source, resolution));
  }
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: invalid JSON: {}", source, e.what()));
  }
  if (!root.is_object()) throw std::runtime_error(fmt::format("{}: not a HouseExpo file (expected an object)", source));
  if (!root.contains("verts")) throw std::runtime_error(fmt::format("{}: missing field 'verts'", source));
  const nlohmann::json& verts = root["verts"];
  if (!verts.is_array() || verts.size() < 3) {
    throw std::runtime_error(fmt::format("{}: 'verts' must be an array of at least 3 [x, y] points", source));
  }
  std::vector<Point> poly;
  for (std::size_t i = 0; i < verts.size(); ++i)
    poly.push_back(point_of(verts[i], source, fmt::format("verts[{}]", i)));

  Point lo = poly[0], hi = poly[0];
  auto widen = [&](Point p) {
    lo = Point{std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = Point{std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  for (const Point& p : poly) widen(p);
  if (root.contains("bbox")) {
    const nlohmann::json& bbox = root["bbox"];
    if (!bbox.is_object() || !bbox.contains("min") || !bbox.contains("max")) {
      throw std::runtime_error(fmt::format("{}: 'bbox' must be an object with 'min' and 'max'", source));
    }
    widen(point_of(bbox["min"], source, "bbox.min"));
    widen(point_of(bbox["max"], source, "bbox.max"));
  }
  const double cells_x = std::ceil((hi.x - lo.x) / resolution) + 2 * kMargin;
  const double cells_y = std::ceil((hi.y - lo.y) / resolution) + 2 * kMargin;
  if (cells_x > kMaxMapSide || cells_y > kMaxMapSide) {
    throw std::runtime_error(fmt::format("{}: {:.0f}x{:.0f} cells at {} m/cell exceed {} per side", source, cells_x,
                                         cells_y, resolution, kMaxMapSide));
  }
  Occupancy occ;
  occ.width = static_cast<int>(cells_x);
  occ.height = static_cast<int>(cells_y);
  occ.cells.resize(static_cast<std::size_t>(occ.width) * static_cast<std::size_t>(occ.height));
  for (int y = 0; y < occ.height; ++y) {
    for (int x = 0; x < occ.width; ++x) {
      const Point centre{lo.x + (x - kMargin + 0.5) * resolution, lo.y + (y - kMargin + 0.5) * resolution};
      occ.cells[static_cast<std::size_t>(y * occ.width + x)] =
          inside(poly, centre) ? CellClass::kFree : CellClass::kWall;
    }
  }
  if (root.contains("id") && root["id"].is_string()) name = root["id"].get<std::string>();
  return building_from_occupancy(occ, std::move(name), source);
}

}  // namespace surveyor::maps
