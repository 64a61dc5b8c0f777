# surveyor_predictor_service: the predictor service loop (service.cpp) and its client (predictor_client.cpp);
# surveyor-predictor is the service's thin main.
add_library(surveyor_predictor_service STATIC service.cpp predictor_client.cpp service_source.cpp)
surveyor_target_defaults(surveyor_predictor_service)
target_link_libraries(surveyor_predictor_service PUBLIC surveyor_predict surveyor_dds surveyor_wire PRIVATE fmt::fmt)

add_executable(surveyor-predictor predictor_main.cpp)
surveyor_target_defaults(surveyor-predictor)
target_link_libraries(surveyor-predictor PRIVATE surveyor_predictor_service CLI11::CLI11)

# surveyor-predictor-bench: round-trip latency / throughput of a running service (bench.sh runs the grid).
add_executable(surveyor-predictor-bench predictor_bench_main.cpp)
surveyor_target_defaults(surveyor-predictor-bench)
target_link_libraries(surveyor-predictor-bench PRIVATE surveyor_predictor_service surveyor_models CLI11::CLI11)
