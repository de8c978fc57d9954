add_library(pushtamp_pddl
  parser.cpp
  grounding.cpp
  state_space.cpp
  heuristic.cpp
  search.cpp
  hill_climbing.cpp
  restarts.cpp
  landmarks.cpp
  projection.cpp
  plan.cpp
  lifted_validator.cpp
  planner.cpp
)
target_link_libraries(pushtamp_pddl PUBLIC pushtamp_common)
