# The surveyor CLI: one file per subcommand in surveyor_tools (so tests can link them), a thin main.
add_library(surveyor_tools STATIC
  commands.cpp
  cmd_maps.cpp
  cmd_eval.cpp
  cmd_tune_frontier.cpp
  cmd_goal_headroom.cpp
  cmd_train.cpp
  cmd_plot.cpp
  cmd_launch.cpp
  cmd_monitor.cpp
  cmd_predictor.cpp
  cmd_bench.cpp
  run_status.cpp
  supervisor.cpp
  eval_results.cpp
  eval_runner.cpp
  path_figure.cpp
  planner_factory.cpp)
surveyor_target_defaults(surveyor_tools)
target_link_libraries(surveyor_tools PUBLIC surveyor_common surveyor_learner surveyor_distributed surveyor_predictor_service surveyor_nn_workloads CLI11::CLI11
                                            opencv_imgproc)

add_executable(surveyor main.cpp)
surveyor_target_defaults(surveyor)
target_link_libraries(surveyor PRIVATE surveyor_tools)
# launch starts these from the same folder (surveyor-predictor with --predictor).
add_dependencies(surveyor surveyor-learner surveyor-actor surveyor-predictor)
