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

# The learner under a flood of valid chunks (issue 5: memory must stay bounded): a real surveyor-learner on
# deploy/configs/ppo_d1_98.yaml (64x64 observations, 4 envs x 128 steps per chunk, as `launch --actors 4`),
# flooded for 15 s from 4 actor ids (longer, up to 50 s, until an update is seen). Fails if its peak RSS passes 800 MB (it stays near 215 MB; before the
# bounded drain of learner/distributed_learner.cpp it reached 2.6-2.8 GB with 0-2 updates), if the flood is
# not at least 5x what it trains on (it is 15-29x), if no update runs during it, if the learner does not exit
# within 30 s of SIGTERM, or if a chunk is rejected.
# Bad arguments exit 64 with a message naming the option and value.
if(SURVEYOR_BUILD_TESTS)
  set(_bench_env "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
  add_test(NAME TransportBench.LearnerMemoryBoundedUnderFlood
           COMMAND surveyor_transport_bench flood --learner $<TARGET_FILE:surveyor-learner> --seconds 15 --max-seconds 50 --actors 4
                   --config ${PROJECT_SOURCE_DIR}/deploy/configs/ppo_d1_98.yaml --bc_steps=0
                   --total_env_steps=100000000 --actor_envs=4 --checkpoint_every=0
                   --max-rss-mb 800 --min-flood-ratio 5 --min-updates 1)
  add_test(NAME TransportBench.BadArgumentsAreNamed
           COMMAND sh -c "$<TARGET_FILE:surveyor_transport_bench> weights --actors 0; test $? -eq 64 &&
                   $<TARGET_FILE:surveyor_transport_bench> weights --actors 2 --mb 1 --config x.yaml; test $? -eq 64 &&
                   $<TARGET_FILE:surveyor_transport_bench> flood --seconds 5; test $? -eq 64 &&
                   $<TARGET_FILE:surveyor_transport_bench> weights --count ten; test $? -eq 64 &&
                   $<TARGET_FILE:surveyor_transport_bench> flood --seconds 20 --max-seconds 10; test $? -eq 64")
  set_tests_properties(TransportBench.LearnerMemoryBoundedUnderFlood TransportBench.BadArgumentsAreNamed
                       PROPERTIES ENVIRONMENT "${_bench_env}" TIMEOUT 120)
  # A starved learner (a loaded host) may not finish an update in 15 s: the flood then goes on until one
  # update was seen, up to 50 s. Not under the sanitizers: ASan's allocator and shadow memory make the RSS
  # bound meaningless there.
  set_tests_properties(TransportBench.LearnerMemoryBoundedUnderFlood PROPERTIES LABELS no_sanitize)
  set_tests_properties(TransportBench.BadArgumentsAreNamed PROPERTIES
                       PASS_REGULAR_EXPRESSION "--actors '0': expected a whole number in \\[1, 64\\].*exclude each other.*flood needs --learner.*--count 'ten'.*--max-seconds 10 is less than --seconds 20")
endif()
