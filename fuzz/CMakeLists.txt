# Fuzz targets, one per parser of outside input (see docs/QUALITY.md). Each <target>_fuzz.cpp defines
# LLVMFuzzerTestOneInput and checks the parser's contract.
#  - Always (with the tests): surveyor_fuzz_replay_<target>, a plain main over the same function, which ctest
#    runs on every file under tests/data/fuzz/<target>/ (the seeds and every minimised crash input), so each
#    finding stays a regression test in the normal and the sanitizer build.
#  - With SURVEYOR_FUZZ (clang only): surveyor_fuzz_<target>, the libFuzzer binary bench/fuzz.sh runs.
set(SURVEYOR_FUZZ_TARGETS map_set ros_map image_import houseexpo config wire safetensors)
set(surveyor_fuzz_libs_map_set surveyor_maps ZLIB::ZLIB)
set(surveyor_fuzz_libs_ros_map surveyor_maps)
set(surveyor_fuzz_libs_image_import surveyor_maps)
set(surveyor_fuzz_libs_houseexpo surveyor_maps)
set(surveyor_fuzz_libs_config surveyor_util)
set(surveyor_fuzz_libs_wire surveyor_wire)
set(surveyor_fuzz_libs_safetensors surveyor_nn)

add_custom_target(surveyor_fuzz_all)
foreach(target IN LISTS SURVEYOR_FUZZ_TARGETS)
  set(libs ${surveyor_fuzz_libs_${target}})
  if(SURVEYOR_FUZZ)
    add_executable(surveyor_fuzz_${target} ${target}_fuzz.cpp)
    surveyor_target_defaults(surveyor_fuzz_${target})
    target_link_libraries(surveyor_fuzz_${target} PRIVATE ${libs} spdlog::spdlog)
    target_link_options(surveyor_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    add_dependencies(surveyor_fuzz_all surveyor_fuzz_${target})
  endif()
  if(SURVEYOR_BUILD_TESTS)
    add_executable(surveyor_fuzz_replay_${target} ${target}_fuzz.cpp replay_main.cpp)
    surveyor_target_defaults(surveyor_fuzz_replay_${target})
    target_link_libraries(surveyor_fuzz_replay_${target} PRIVATE ${libs} spdlog::spdlog)
    add_test(NAME fuzz_replay.${target}
             COMMAND surveyor_fuzz_replay_${target} ${PROJECT_SOURCE_DIR}/tests/data/fuzz/${target})
    set_tests_properties(fuzz_replay.${target} PROPERTIES
                         ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
  endif()
endforeach()

# Regenerates the committed seeds: run from the source root, `surveyor_fuzz_make_seeds tests/data/fuzz`.
add_executable(surveyor_fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
surveyor_target_defaults(surveyor_fuzz_make_seeds)
target_link_libraries(surveyor_fuzz_make_seeds PRIVATE surveyor_maps surveyor_util surveyor_wire surveyor_nn
                                                     ZLIB::ZLIB)
