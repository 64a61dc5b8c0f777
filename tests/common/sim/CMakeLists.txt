surveyor_add_test(test_sim SOURCES sensor_test.cpp mapping_env_test.cpp observation_test.cpp LIBS surveyor_sim)
