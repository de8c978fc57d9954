# a project outside pushtamp's tree, built against an installed pushtamp (tests/install/install.sh):
# find_package and one imported target are all it takes
cmake_minimum_required(VERSION 3.25)
project(pushtamp_outside LANGUAGES CXX)
find_package(pushtamp 0.1 REQUIRED)
add_executable(outside main.cpp)
target_link_libraries(outside PRIVATE pushtamp::hybrid)
