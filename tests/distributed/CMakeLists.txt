# the group tests are registered by hand: one runs plainly, the other under mpirun with two ranks
# (openmpi refuses root unless told; ci runs as root)
add_executable(test_distributed group_test.cpp)
target_link_libraries(test_distributed PRIVATE pushtamp_distributed GTest::gtest GTest::gtest_main)
add_test(NAME Group.APlainProcessIsAGroupOfOne COMMAND test_distributed --gtest_filter=Group.APlainProcessIsAGroupOfOne)
find_program(PUSHTAMP_MPIRUN mpirun REQUIRED)
add_test(NAME Group.RanksGatherInRankOrder
         COMMAND ${PUSHTAMP_MPIRUN} -np 2 --oversubscribe $<TARGET_FILE:test_distributed> --gtest_filter=Group.RanksGatherInRankOrder)
set_tests_properties(Group.RanksGatherInRankOrder PROPERTIES
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none"
  TIMEOUT 120)
