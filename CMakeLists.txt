cmake_minimum_required(VERSION 3.25)
project(pushtamp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "build type" FORCE)
endif()

option(PUSHTAMP_BUILD_TESTS "build the gtest suites" ON)
option(PUSHTAMP_BUILD_BENCH "build the google benchmarks" ON)
option(PUSHTAMP_SANITIZE "build with address and undefined-behaviour sanitizers" OFF)

add_compile_options(-Wall -Wextra)
if(PUSHTAMP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# assets are read from the source tree unless PUSHTAMP_ASSETS points elsewhere at run time
set(PUSHTAMP_ASSET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")
set(PUSHTAMP_SHADER_DIR "${CMAKE_CURRENT_SOURCE_DIR}/shaders")
set(PUSHTAMP_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)

add_subdirectory(engine)
add_subdirectory(app)

if(PUSHTAMP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(PUSHTAMP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
