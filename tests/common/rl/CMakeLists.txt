surveyor_add_test(test_rl SOURCES gae_test.cpp vec_env_test.cpp LIBS surveyor_rl)
