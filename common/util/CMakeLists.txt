add_library(surveyor_util STATIC atomic_file.cpp config_table.cpp)
surveyor_target_defaults(surveyor_util)
target_link_libraries(surveyor_util PUBLIC spdlog::spdlog nlohmann_json::nlohmann_json PRIVATE yaml-cpp)
target_link_libraries(surveyor_common INTERFACE surveyor_util)
