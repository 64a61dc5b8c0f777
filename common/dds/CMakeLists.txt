# common/dds: RAII over the Cyclone DDS C API (entities, QoS presets, run partitions, waitsets) and the
# typed Writer/Reader templates over common/wire's topic bindings. Knows nothing of RL.
add_library(surveyor_dds STATIC error.cpp entity.cpp participant.cpp qos.cpp run_scope.cpp waitset.cpp
                                status_wait.cpp samples.cpp)
surveyor_target_defaults(surveyor_dds)
target_link_libraries(surveyor_dds PUBLIC CycloneDDS::ddsc spdlog::spdlog)
target_link_libraries(surveyor_common INTERFACE surveyor_dds)
