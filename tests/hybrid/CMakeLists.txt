pushtamp_add_test(test_hybrid SOURCES contact_sheet_test.cpp evaluation_test.cpp hybrid_planner_test.cpp hybrid_world_test.cpp
                  scene_estimator_test.cpp
                  LIBS pushtamp_hybrid)
