#include "tests/support/test_maps.hpp"

#include <stdexcept>

namespace surveyor::testing {

Map map_from_ascii(const std::vector<std::string>& rows, std::string name) {
  Map map;
  map.name = std::move(name);
  map.height = static_cast<int>(rows.size());
  map.width = rows.empty() ? 0 : static_cast<int>(rows[0].size());
  map.obstacle.assign(static_cast<std::size_t>(map.width * map.height), 1);
  map.building.assign(static_cast<std::size_t>(map.width * map.height), 0);
  for (int y = 0; y < map.height; ++y) {
    if (static_cast<int>(rows[static_cast<std::size_t>(y)].size()) != map.width) {
      throw std::invalid_argument("map_from_ascii: rows differ in length");
    }
    for (int x = 0; x < map.width; ++x) {
      const char c = rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)];
      const auto i = static_cast<std::size_t>(map.index(x, y));
      if (c == ' ') continue;
      map.building[i] = 1;
      map.obstacle[i] = (c == '#') ? 1 : 0;
      if (c == 'S') map.start = Cell{x, y};
    }
  }
  return map;
}

Map empty_room(int w, int h) {
  std::vector<std::string> rows;
  rows.emplace_back(static_cast<std::size_t>(w + 2), ' ');
  std::string row(static_cast<std::size_t>(w + 2), '.');
  row.front() = ' ';
  row.back() = ' ';
  for (int y = 0; y < h; ++y) rows.push_back(row);
  rows.emplace_back(static_cast<std::size_t>(w + 2), ' ');
  rows[1][1] = 'S';
  return map_from_ascii(rows, "empty_room");
}

}  // namespace surveyor::testing
