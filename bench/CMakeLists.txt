# Micro-benchmarks (Google Benchmark) and throughput runs; results go to docs/BENCHMARKS.md.

# The NN workloads, shared by `surveyor bench nn` (tools/cmd_bench.cpp) and surveyor_bench_nn; built in every
# configuration (the CLI needs it), the benchmark executables only with SURVEYOR_BUILD_BENCH.
add_library(surveyor_nn_workloads STATIC nn_workloads.cpp)
surveyor_target_defaults(surveyor_nn_workloads)
target_link_libraries(surveyor_nn_workloads PUBLIC surveyor_models)

if(NOT SURVEYOR_BUILD_BENCH)
  return()
endif()

add_executable(surveyor_bench_sim sim_bench.cpp)
surveyor_target_defaults(surveyor_bench_sim)
target_link_libraries(surveyor_bench_sim PRIVATE surveyor_common benchmark::benchmark)

# Transport: multi-process Cyclone DDS figures on loopback (weights to N actors, trajectory MB/s, a learner
# under a chunk flood); a plain executable (no Google Benchmark needed). It links the distributed learner's
# library for the real policy's weights and the chunk shape of a run config.
add_executable(surveyor_transport_bench transport_bench.cpp)
surveyor_target_defaults(surveyor_transport_bench)
target_link_libraries(surveyor_transport_bench PRIVATE surveyor_distributed surveyor_dds surveyor_wire)

# NN: the paper's two networks on common/nn, forward and train-step throughput (docs/BENCHMARKS.md, "NN").
add_executable(surveyor_bench_nn nn_bench.cpp)
surveyor_target_defaults(surveyor_bench_nn)
target_link_libraries(surveyor_bench_nn PRIVATE surveyor_nn_workloads benchmark::benchmark)

