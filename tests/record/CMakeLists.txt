pushtamp_add_test(test_record SOURCES bag_test.cpp action_test.cpp recorder_test.cpp recording_test.cpp replay_test.cpp LIBS pushtamp_record pushtamp_render)
