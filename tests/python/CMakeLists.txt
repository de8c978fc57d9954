# the python module's tests (pytest; docs/python.md): the bindings' round trips against the cli,
# the gym env's api checks (every check of gymnasium's env_checker), the torchscript policy
# against the c++ one. one ctest case runs the whole pytest session
add_test(NAME python_pytest
         COMMAND ${PUSHTAMP_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python_pytest PROPERTIES
  ENVIRONMENT "PYTHONPATH=${PUSHTAMP_PYTHON_DIR};PUSHTAMP_CLI=$<TARGET_FILE:pushtamp>;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300
  # among the longest: start it first
  COST 60)
