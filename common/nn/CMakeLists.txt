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
  layers/merge.cpp
  init/init.cpp
  losses/categorical.cpp
  losses/ppo_loss.cpp
  losses/bce.cpp
  optim/adam.cpp
  optim/grad_clip.cpp
  io/safetensors.cpp
  io/checkpoint.cpp)
surveyor_target_defaults(surveyor_nn)
# errno is never read here; without it GCC vectorises sqrt (Adam) with the exact vsqrtps.
target_compile_options(surveyor_nn PRIVATE -fno-math-errno)
target_link_libraries(surveyor_nn PUBLIC nlohmann_json::nlohmann_json fmt::fmt Threads::Threads
                                  PRIVATE Eigen3::Eigen surveyor_util)
target_link_libraries(surveyor_common INTERFACE surveyor_nn)
