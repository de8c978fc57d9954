pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
add_library(pushtamp_sim
  world.cpp
  robot_drive.cpp
  dropped_scene.cpp
  authors_scene.cpp
  scene_census.cpp
)
target_link_libraries(pushtamp_sim PUBLIC pushtamp_scene pushtamp_robot PRIVATE PkgConfig::BULLET)
