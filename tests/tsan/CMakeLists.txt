# the tests of threaded code under the thread sanitizer (PUSHTAMP_TSAN=ON, scripts/test --tsan,
# build-tsan/). the same test sources as the normal suite, built into executables of their own that
# link only what they need:
#   test_tsan_rl      VecEnv's worker threads (tests/rl/vec_env_test.cpp) over cart-pole and grid-push
#   test_tsan_ui      the studio's JobQueue (tests/ui/jobs_test.cpp), without gl
#   test_tsan_pusher  the parallel evaluation's workers (tests/pusher/evaluation_test.cpp: the random
#                     pusher, two workers, each with its own solver, bullet world and egl context)
# no libtorch: the networks' tests stay out (libtorch's openmp threads are not instrumented).
# opencv's parallel loops run serially here (opencv_serial.cpp); tsan.supp lists what is mesa's.
find_package(Threads REQUIRED)
set(src ${PROJECT_SOURCE_DIR})

pushtamp_add_test(test_tsan_rl
  SOURCES ../rl/vec_env_test.cpp ${src}/engine/rl/vec_env.cpp ${src}/engine/rl/cartpole.cpp ${src}/engine/rl/gridpush.cpp
  LIBS pushtamp_common Threads::Threads LABELS tsan)
pushtamp_add_test(test_tsan_ui SOURCES ../ui/jobs_test.cpp LIBS pushtamp_common Threads::Threads LABELS tsan)
pushtamp_add_test(test_tsan_pusher SOURCES ../pusher/evaluation_test.cpp opencv_serial.cpp LIBS pushtamp_pusher LABELS tsan)
