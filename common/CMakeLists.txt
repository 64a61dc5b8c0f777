# surveyor_common is the pure core (grid, maps, simulator, planners, NN, models) plus the thin DDS/wire edge.
# Each subfolder is its own static library with explicit dependencies (nn knows nothing of maps, the
# simulator nothing of DDS); surveyor_common links them all for executables that want everything.
add_library(surveyor_common INTERFACE)

add_subdirectory(util)
add_subdirectory(grid)
add_subdirectory(maps)
add_subdirectory(sim)
add_subdirectory(planning)
add_subdirectory(rl)
add_subdirectory(nn)
add_subdirectory(models)
add_subdirectory(predict)
add_subdirectory(dds)
add_subdirectory(wire)
