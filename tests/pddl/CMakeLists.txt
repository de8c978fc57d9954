pushtamp_add_test(test_pddl
  SOURCES parser_test.cpp grounding_test.cpp heuristic_test.cpp search_test.cpp plan_test.cpp tamp_domain_test.cpp projection_test.cpp landmark_test.cpp type_buckets_test.cpp restarts_test.cpp
  LIBS pushtamp_pddl)
