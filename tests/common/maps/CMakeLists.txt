surveyor_add_test(test_maps
  SOURCES generate_test.cpp map_set_test.cpp ros_map_test.cpp import_test.cpp stats_render_test.cpp
  LIBS surveyor_maps surveyor_util ZLIB::ZLIB)
