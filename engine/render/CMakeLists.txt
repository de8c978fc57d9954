# opengl 3.3 core through glvnd (libOpenGL + libEGL); meshes through assimp
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(assimp REQUIRED)
add_library(pushtamp_render
  gl.cpp
  egl_context.cpp
  camera.cpp
  mesh.cpp
  shader.cpp
  renderer.cpp
  scene_draw.cpp
)
target_link_libraries(pushtamp_render
  PUBLIC pushtamp_common pushtamp_scene pushtamp_robot nlohmann_json::nlohmann_json OpenGL::OpenGL
  PRIVATE OpenGL::EGL assimp::assimp)
