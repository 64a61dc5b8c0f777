# A second process for the liveliness and two-process tests (started and SIGKILLed by test_dds).
add_executable(surveyor_dds_test_peer dds_test_peer.cpp)
surveyor_target_defaults(surveyor_dds_test_peer)
target_link_libraries(surveyor_dds_test_peer PRIVATE surveyor_dds surveyor_wire)
set_target_properties(surveyor_dds_test_peer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

surveyor_add_test(test_dds
  SOURCES entity_test.cpp participant_test.cpp pubsub_test.cpp backpressure_test.cpp liveliness_test.cpp
          cluster_config_test.cpp waitset_test.cpp
  LIBS surveyor_dds surveyor_wire)
# Paths as compile definitions: ctest passes only the first entry of SURVEYOR_TEST_ENV (CYCLONEDDS_URI).
target_compile_definitions(test_dds PRIVATE SURVEYOR_DDS_TEST_PEER="$<TARGET_FILE:surveyor_dds_test_peer>"
                                            SURVEYOR_CLUSTER_XML="${PROJECT_SOURCE_DIR}/deploy/cyclonedds/cluster.xml")
add_dependencies(test_dds surveyor_dds_test_peer)
