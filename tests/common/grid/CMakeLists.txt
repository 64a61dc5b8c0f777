surveyor_add_test(test_grid SOURCES map_test.cpp LIBS surveyor_grid)
