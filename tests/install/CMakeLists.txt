# cmake --install and find_package(pushtamp) from a project outside the tree (install.sh)
add_test(NAME install_outside_project COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_outside_project PROPERTIES TIMEOUT 300 LABELS "install")
