surveyor_add_test(test_wire
  SOURCES observation_codec_test.cpp validation_test.cpp conversion_test.cpp
  LIBS surveyor_wire)
