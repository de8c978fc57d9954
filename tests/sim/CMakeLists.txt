pushtamp_add_test(test_sim SOURCES world_test.cpp dropped_scene_test.cpp authors_scene_test.cpp scene_census_test.cpp LIBS pushtamp_sim)
