# the workstation: dear imgui panels over the engine (debian's libimgui-dev, whose static
# library already holds the glfw and opengl3 backends), glfw windows and headless egl.
# depends on engine modules' public headers only.
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
find_package(OpenGL REQUIRED COMPONENTS OpenGL)
find_package(Threads REQUIRED)

add_library(pushtamp_ui
  studio_config.cpp
  log.cpp
  keys.cpp
  orbit_camera.cpp
  gl_texture.cpp
  gamepad.cpp
  push_backend.cpp
  plan_backend.cpp
  studio_state.cpp
  panel.cpp
  panels/image_overlay.cpp
  panels/scene_panel.cpp
  panels/plan_panel.cpp
  panels/viewport_panel.cpp
  panels/log_panel.cpp
  panels/observation_panel.cpp
  panels/push_panel.cpp
  panels/monitor_panel.cpp
  metrics_csv.cpp
  panels/teleop_panel.cpp
  panels/teleop_world.cpp
  studio.cpp
  headless.cpp
  script.cpp
  script_parse.cpp
  windowed.cpp
)
target_link_libraries(pushtamp_ui
  PUBLIC pushtamp_record pushtamp_perception pushtamp_render pushtamp_robot pushtamp_scene pushtamp_common
         PkgConfig::IMGUI nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::GLFW3 OpenGL::OpenGL Threads::Threads ${CMAKE_DL_LIBS})

# the push panel executes pushes once engine/push exists; until then it says it cannot
option(PUSHTAMP_UI_WITH_PUSH "studio: execute pushes through engine/push when it is built" ON)
if(PUSHTAMP_UI_WITH_PUSH AND TARGET pushtamp_push)
  target_sources(pushtamp_ui PRIVATE push_backend_engine.cpp)
  target_link_libraries(pushtamp_ui PUBLIC pushtamp_push)
  target_compile_definitions(pushtamp_ui PRIVATE PUSHTAMP_UI_HAVE_PUSH=1)
endif()

# the plan panel lists and plays the tamp solver's plan once engine/tamp exists
option(PUSHTAMP_UI_WITH_TAMP "studio: solve plans through engine/tamp when it is built" ON)
if(PUSHTAMP_UI_WITH_TAMP AND TARGET pushtamp_tamp)
  target_sources(pushtamp_ui PRIVATE plan_backend_engine.cpp)
  target_link_libraries(pushtamp_ui PUBLIC pushtamp_tamp)
  target_compile_definitions(pushtamp_ui PRIVATE PUSHTAMP_UI_HAVE_TAMP=1)
endif()

# the pusher and hybrid panels run engine/pusher and engine/hybrid on worker threads (they link
# libtorch through engine/rl; no ui file includes it)
option(PUSHTAMP_UI_WITH_PUSHER "studio: the pusher and hybrid panels when engine/hybrid is built" ON)
if(PUSHTAMP_UI_WITH_PUSHER AND TARGET pushtamp_hybrid AND PUSHTAMP_UI_WITH_PUSH AND PUSHTAMP_UI_WITH_TAMP)
  target_sources(pushtamp_ui PRIVATE panels/pusher_world.cpp panels/pusher_panel.cpp panels/hybrid_panel.cpp)
  target_link_libraries(pushtamp_ui PUBLIC pushtamp_hybrid)
  target_compile_definitions(pushtamp_ui PRIVATE PUSHTAMP_UI_HAVE_PUSHER=1)
endif()
