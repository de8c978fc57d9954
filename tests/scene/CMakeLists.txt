pushtamp_add_test(test_scene SOURCES scene_test.cpp scene_json_test.cpp scene_generators_test.cpp demo_config_test.cpp
  support_test.cpp shape_mesh_test.cpp object_set_test.cpp LIBS pushtamp_scene)
