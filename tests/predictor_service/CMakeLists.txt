# The predictor service: in-process tests of batching, validation, reload and the client, and a multi-process
# run of the real surveyor-predictor (3 clients, a malformed request, a SIGKILL restart, a hot reload).
surveyor_add_test(test_predictor_service SOURCES service_test.cpp service_process_test.cpp
                  LIBS surveyor_predictor_service)
add_dependencies(test_predictor_service surveyor-predictor)
