# glfw only for the window test: the engine itself never opens a window
find_package(glfw3 REQUIRED)
pushtamp_add_test(test_render
  SOURCES camera_test.cpp mesh_test.cpp egl_context_test.cpp renderer_test.cpp golden_test.cpp cli_test.cpp glfw_window_test.cpp
    scene_draw_test.cpp
  LIBS pushtamp_render pushtamp_perception pushtamp_sim glfw opencv_imgcodecs)
# the cli test runs the built tool (built first; its absence fails the test)
if(TARGET pushtamp)
  target_compile_definitions(test_render PRIVATE PUSHTAMP_CLI_PATH="$<TARGET_FILE:pushtamp>")
  add_dependencies(test_render pushtamp)
endif()
