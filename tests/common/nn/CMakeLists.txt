surveyor_add_test(test_nn
  SOURCES
    gemm_test.cpp
    conv2d_test.cpp
    conv_transpose2d_test.cpp
    linear_test.cpp
    activations_test.cpp
    graph_test.cpp
    gradcheck_test.cpp
    categorical_test.cpp
    ppo_loss_test.cpp
    bce_test.cpp
    optim_test.cpp
    init_test.cpp
    safetensors_test.cpp
    checkpoint_test.cpp
  LIBS surveyor_nn surveyor_util)
