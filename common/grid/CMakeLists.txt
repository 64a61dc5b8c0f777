add_library(surveyor_grid STATIC map.cpp)
surveyor_target_defaults(surveyor_grid)
target_link_libraries(surveyor_grid PUBLIC spdlog::spdlog)
target_link_libraries(surveyor_common INTERFACE surveyor_grid)
