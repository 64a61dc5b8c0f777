include(GoogleTest)

# Every test process talks DDS over loopback only. (gtest_discover_tests passes only one ENVIRONMENT
# entry through, so the source and binary folders reach tests as compile definitions instead.)
set(SURVEYOR_TEST_ENV "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

add_library(surveyor_test_support STATIC support/test_maps.cpp)
surveyor_target_defaults(surveyor_test_support)
target_link_libraries(surveyor_test_support PUBLIC surveyor_grid GTest::gtest)

# surveyor_add_test(NAME SOURCES... LIBS ...): one gtest binary, each TEST a ctest entry.
function(surveyor_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  surveyor_target_defaults(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} surveyor_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SURVEYOR_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SURVEYOR_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES ENVIRONMENT "${SURVEYOR_TEST_ENV}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(learner)
add_subdirectory(actors)
add_subdirectory(tools)
add_subdirectory(predictor_service)
