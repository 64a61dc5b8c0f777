# CLI integration tests.
surveyor_add_test(test_tools SOURCES eval_results_test.cpp LIBS surveyor_tools)
surveyor_add_test(test_maps_cli SOURCES maps_cli_test.cpp LIBS surveyor_util)
add_dependencies(test_maps_cli surveyor)
