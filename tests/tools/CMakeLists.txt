# CLI unit and integration tests (the integration tests run the real surveyor binary).
surveyor_add_test(test_tools SOURCES eval_results_test.cpp eval_runner_test.cpp LIBS surveyor_tools)
surveyor_add_test(test_cli SOURCES maps_cli_test.cpp eval_cli_test.cpp bench_cli_test.cpp goal_headroom_cli_test.cpp LIBS surveyor_util nlohmann_json::nlohmann_json)
add_dependencies(test_cli surveyor)
# surveyor launch / monitor with the real learner and actor executables.
surveyor_add_test(test_launch SOURCES launch_cli_test.cpp LIBS surveyor_distributed surveyor_maps surveyor_predictor_service)
add_dependencies(test_launch surveyor surveyor-learner surveyor-actor surveyor-predictor)
# The map predictor's commands (train-predictor, eval-predictor, tune-predictor) with the real binary.
surveyor_add_test(test_predictor_cli SOURCES predictor_cli_test.cpp LIBS surveyor_util nlohmann_json::nlohmann_json)
add_dependencies(test_predictor_cli surveyor)
# eval --predictor-service with the real surveyor-predictor on loopback DDS.
surveyor_add_test(test_eval_service SOURCES eval_service_cli_test.cpp LIBS surveyor_util nlohmann_json::nlohmann_json)
add_dependencies(test_eval_service surveyor surveyor-predictor)
# tools/experiments/move_starts.py (needs python3, which tools/install_deps.sh installs) against the C++ map-set reader,
# tools/experiments/episode_returns.py against hand-worked returns,
# and the arguments tools/experiments/prior_eval.sh refuses.
surveyor_add_test(test_experiment_scripts SOURCES move_starts_script_test.cpp prior_eval_script_test.cpp episode_returns_script_test.cpp LIBS surveyor_maps surveyor_util ZLIB::ZLIB)
