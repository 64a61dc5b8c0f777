# surveyor_maps: map generators (D1, D2), the map-set file, importers/exporters, statistics and rendering.
add_library(surveyor_maps STATIC
  canvas.cpp
  gen_d1.cpp
  gen_d2.cpp
  generate.cpp
  houseexpo.cpp
  import.cpp
  invariants.cpp
  map_set.cpp
  occupancy.cpp
  pgm.cpp
  render.cpp
  ros_map.cpp
  stats.cpp
)
surveyor_target_defaults(surveyor_maps)
target_link_libraries(surveyor_maps
  PUBLIC surveyor_grid
  PRIVATE surveyor_util spdlog::spdlog ZLIB::ZLIB nlohmann_json::nlohmann_json yaml-cpp
          opencv_core opencv_imgcodecs)
target_link_libraries(surveyor_common INTERFACE surveyor_maps)
