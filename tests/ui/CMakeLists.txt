pushtamp_add_test(test_ui
  SOURCES studio_config_test.cpp orbit_camera_test.cpp script_test.cpp headless_test.cpp cli_test.cpp jobs_test.cpp
          workstation_test.cpp teleop_panel_test.cpp gamepad_test.cpp
  LIBS pushtamp_ui opencv_imgcodecs)
# the cli tests run the built studio (headless, and windowed under xvfb-run)
if(TARGET pushtamp-studio AND TARGET test_ui)
  target_compile_definitions(test_ui PRIVATE PUSHTAMP_STUDIO_PATH="$<TARGET_FILE:pushtamp-studio>")
  add_dependencies(test_ui pushtamp-studio)
endif()
# the panels' tests know which backends the studio was built with (ui/CMakeLists.txt)
if(TARGET test_ui AND PUSHTAMP_UI_WITH_PUSH AND TARGET pushtamp_push)
  target_compile_definitions(test_ui PRIVATE PUSHTAMP_TEST_UI_HAVE_PUSH=1)
endif()
if(TARGET test_ui AND PUSHTAMP_UI_WITH_TAMP AND TARGET pushtamp_tamp)
  target_compile_definitions(test_ui PRIVATE PUSHTAMP_TEST_UI_HAVE_TAMP=1)
endif()
if(TARGET test_ui AND PUSHTAMP_UI_WITH_PUSHER AND TARGET pushtamp_hybrid AND PUSHTAMP_UI_WITH_PUSH AND PUSHTAMP_UI_WITH_TAMP)
  target_compile_definitions(test_ui PRIVATE PUSHTAMP_TEST_UI_HAVE_PUSHER=1)
endif()
