# the command-line tool: one file per subcommand, registered in main.cpp
add_executable(pushtamp
  pushtamp/main.cpp
  pushtamp/cli_output.cpp
  pushtamp/cmd_scene.cpp
  pushtamp/cmd_kinematics.cpp
  pushtamp/cmd_demo.cpp
)
target_link_libraries(pushtamp PRIVATE
  pushtamp_scene pushtamp_robot pushtamp_sim
  CLI11::CLI11 nlohmann_json::nlohmann_json)
