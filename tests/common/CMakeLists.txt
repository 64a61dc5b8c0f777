add_subdirectory(grid)
add_subdirectory(sim)
add_subdirectory(planning)
add_subdirectory(rl)
