# the cli, run as a user would: exit codes, messages, --json output
add_executable(test_cli cli_test.cpp dataset_test.cpp teleop_cli_test.cpp train_mpi_test.cpp)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR})
find_program(PUSHTAMP_MPIRUN mpirun REQUIRED)
target_compile_definitions(test_cli PRIVATE PUSHTAMP_CLI="$<TARGET_FILE:pushtamp>" PUSHTAMP_MPIRUN="${PUSHTAMP_MPIRUN}")
add_dependencies(test_cli pushtamp)
# the cli's tests hold the suite's longest runs (training and dataset kills, evaluate under mpirun):
# a higher cost starts them first in a fresh build, so none of them is the run's tail
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 PROPERTIES COST 100)
