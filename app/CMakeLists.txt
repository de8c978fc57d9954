# the command-line tool: one file per subcommand, registered in main.cpp
add_executable(pushtamp
  pushtamp/main.cpp
  pushtamp/cli_output.cpp
  pushtamp/cmd_scene.cpp
  pushtamp/cmd_scene_census.cpp
  pushtamp/cmd_kinematics.cpp
  pushtamp/cmd_demo.cpp
  pushtamp/cmd_render.cpp
  pushtamp/cmd_push.cpp
  pushtamp/cmd_rl.cpp
  pushtamp/cmd_plan.cpp
  pushtamp/cmd_solve.cpp
  pushtamp/cmd_dataset.cpp
  pushtamp/cmd_train_pusher.cpp
  pushtamp/cmd_eval_pusher.cpp
  pushtamp/cmd_hybrid.cpp
  pushtamp/cmd_evaluate.cpp
  pushtamp/cmd_check_verdicts.cpp
  pushtamp/cmd_perceive.cpp
  pushtamp/cmd_teleop.cpp
  pushtamp/cmd_replay.cpp
  pushtamp/cmd_export_policy.cpp
)
target_link_libraries(pushtamp PRIVATE
  pushtamp_scene pushtamp_robot pushtamp_sim pushtamp_render pushtamp_perception pushtamp_push
  pushtamp_rl pushtamp_pddl pushtamp_tamp pushtamp_pusher pushtamp_hybrid pushtamp_distributed pushtamp_teleop
  pushtamp_record
  CLI11::CLI11 nlohmann_json::nlohmann_json)

# the workstation (ui/): a glfw window, or --headless with scripted inputs and screenshots
add_executable(pushtamp-studio pushtamp-studio/main.cpp)
target_link_libraries(pushtamp-studio PRIVATE pushtamp_ui CLI11::CLI11 nlohmann_json::nlohmann_json)

# ros 1: the bridge that runs the hybrid planner on a robot, and the simulated robot and camera
if(TARGET pushtamp_ros)
  add_executable(pushtamp-ros pushtamp-ros/main.cpp)
  target_link_libraries(pushtamp-ros PRIVATE pushtamp_ros CLI11::CLI11)
  add_executable(pushtamp-ros-sim pushtamp-ros-sim/main.cpp)
  target_link_libraries(pushtamp-ros-sim PRIVATE pushtamp_ros CLI11::CLI11)
endif()
