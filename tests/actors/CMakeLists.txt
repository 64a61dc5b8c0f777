surveyor_add_test(test_actors SOURCES actor_test.cpp LIBS surveyor_actors)
