pushtamp_add_test(test_tamp SOURCES stream_test.cpp stream_solver_test.cpp solver_test.cpp execution_test.cpp
  grasp_sweep_test.cpp bin_picking_test.cpp tamp_config_test.cpp LIBS pushtamp_tamp pushtamp_scene)
