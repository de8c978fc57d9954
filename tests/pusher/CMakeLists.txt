pushtamp_add_test(test_pusher
  SOURCES
    dataset_progress_test.cpp
    evaluation_test.cpp
    heuristic_pusher_test.cpp
    learned_pusher_test.cpp
    push_env_test.cpp
    push_episode_test.cpp
    scene_dataset_test.cpp
    start_sampler_test.cpp
    training_test.cpp
  LIBS pushtamp_pusher)
