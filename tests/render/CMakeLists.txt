# glfw only for the window test: the engine itself never opens a window
find_package(glfw3 REQUIRED)
pushtamp_add_test(test_render
  SOURCES camera_test.cpp mesh_test.cpp egl_context_test.cpp renderer_test.cpp golden_test.cpp cli_test.cpp glfw_window_test.cpp
  LIBS pushtamp_render pushtamp_perception pushtamp_sim glfw)
# the cli test runs the built tool (skipped when it has not been built)
if(TARGET pushtamp)
  target_compile_definitions(test_render PRIVATE PUSHTAMP_CLI_PATH="$<TARGET_FILE:pushtamp>")
endif()
