# CLI integration tests.
surveyor_add_test(test_maps_cli SOURCES maps_cli_test.cpp LIBS surveyor_util)
add_dependencies(test_maps_cli surveyor)
target_compile_definitions(test_maps_cli PRIVATE SURVEYOR_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
