pushtamp_add_test(test_ui
  SOURCES studio_config_test.cpp orbit_camera_test.cpp script_test.cpp headless_test.cpp cli_test.cpp
  LIBS pushtamp_ui)
# the cli tests run the built studio (headless, and windowed under xvfb-run)
if(TARGET pushtamp-studio AND TARGET test_ui)
  target_compile_definitions(test_ui PRIVATE PUSHTAMP_STUDIO_PATH="$<TARGET_FILE:pushtamp-studio>")
  add_dependencies(test_ui pushtamp-studio)
endif()
