# The surveyor CLI: one file per subcommand, main.cpp only wires them together.
add_executable(surveyor main.cpp commands.cpp cmd_maps.cpp cmd_eval.cpp)
surveyor_target_defaults(surveyor)
target_link_libraries(surveyor PRIVATE surveyor_common CLI11::CLI11)
