pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
add_library(pushtamp_robot
  kinematic_tree.cpp
  urdf_loader.cpp
  inverse_kinematics.cpp
  robot_model.cpp
)
target_link_libraries(pushtamp_robot PUBLIC pushtamp_common PRIVATE PkgConfig::URDFDOM)
