surveyor_add_test(test_nn
  SOURCES
    gemm_test.cpp
    conv2d_test.cpp
    conv_transpose2d_test.cpp
    linear_test.cpp
    activations_test.cpp
    graph_test.cpp
    gradcheck_test.cpp
  LIBS surveyor_nn)
