add_library(surveyor_sim STATIC sensor.cpp knowledge.cpp mapping_env.cpp observation.cpp)
surveyor_target_defaults(surveyor_sim)
target_link_libraries(surveyor_sim PUBLIC surveyor_grid)
target_link_libraries(surveyor_common INTERFACE surveyor_sim)
