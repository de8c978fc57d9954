add_library(pushtamp_tamp
  stream.cpp
  stream_solver.cpp
  bin_picking.cpp
  bin_picking_grasps.cpp
  grasp_sweep.cpp
  tamp_config.cpp
  solver.cpp
  execution.cpp
)
target_link_libraries(pushtamp_tamp PUBLIC pushtamp_pddl pushtamp_motion pushtamp_execute nlohmann_json::nlohmann_json)
