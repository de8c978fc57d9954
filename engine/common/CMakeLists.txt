add_library(pushtamp_common
  assets.cpp
  error.cpp
  json_reader.cpp
  png.cpp
  rotation.cpp
  step_status.cpp
)
target_include_directories(pushtamp_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(PNG REQUIRED)
target_link_libraries(pushtamp_common PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE PNG::PNG)
target_compile_definitions(pushtamp_common PRIVATE
  PUSHTAMP_ASSET_DIR="${PUSHTAMP_ASSET_DIR}"
  PUSHTAMP_SHADER_DIR="${PUSHTAMP_SHADER_DIR}")
