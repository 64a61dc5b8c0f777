# common/nn: tensors, layers, losses, optimiser, checkpoints. Knows nothing of maps or RL.
add_library(surveyor_nn STATIC
  tensor.cpp
  thread_pool.cpp
  parameters.cpp
  graph.cpp
  kernels/gemm_avx512.cpp
  kernels/gemm_portable.cpp
  layers/parallel.cpp
  layers/conv2d.cpp
  layers/conv_transpose2d.cpp
  layers/linear.cpp
  layers/activations.cpp
  layers/flatten.cpp
  layers/merge.cpp)
surveyor_target_defaults(surveyor_nn)
target_link_libraries(surveyor_nn PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
                                  PRIVATE surveyor_util)
target_link_libraries(surveyor_common INTERFACE surveyor_nn)
