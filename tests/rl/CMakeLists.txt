pushtamp_add_test(test_rl
  SOURCES
    cartpole_test.cpp
    checkpoint_state_test.cpp
    config_test.cpp
    export_test.cpp
    gridpush_test.cpp
    metrics_test.cpp
    policy_test.cpp
    ppo_test.cpp
    rollout_exchange_test.cpp
    rollout_test.cpp
    train_test.cpp
    vec_env_test.cpp
  LIBS pushtamp_rl)
