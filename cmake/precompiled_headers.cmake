# precompiled headers: the third-party headers nearly every source parses (the standard library,
# nlohmann json, eigen, opencv core) are compiled once into pushtamp_pch, and once more with
# googletest into pushtamp_test_pch; every c++ target of the same flags reuses one of them
# (docs/BENCHMARKS.md, "CI time": parsing them was most of each compile step).
# PUSHTAMP_PCH=OFF builds without them (the sources do not depend on them: each includes what it uses).
option(PUSHTAMP_PCH "precompile the common third-party headers" ON)

set(PUSHTAMP_PCH_HEADERS
  <algorithm> <array> <atomic> <chrono> <cmath> <cstdint> <cstdio> <cstdlib> <cstring> <deque>
  <filesystem> <fstream> <functional> <iomanip> <iostream> <limits> <map> <memory> <mutex>
  <numeric> <optional> <random> <set> <sstream> <stdexcept> <string> <thread> <unordered_map>
  <utility> <variant> <vector>
  <nlohmann/json.hpp> <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp>)

# pushtamp_pch and pushtamp_test_pch: object libraries of one empty source, whose only product
# used by others is the precompiled header
function(pushtamp_make_pch name)
  cmake_parse_arguments(P "" "" "HEADERS;LIBS" ${ARGN})
  set(src "${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp")
  if(NOT EXISTS "${src}")
    file(WRITE "${src}" "// the source of the precompiled header ${name} (cmake/precompiled_headers.cmake)\n")
  endif()
  add_library(${name} OBJECT "${src}")
  find_package(OpenCV REQUIRED COMPONENTS core)
  target_include_directories(${name} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json ${P_LIBS})
  target_precompile_headers(${name} PRIVATE ${P_HEADERS})
endfunction()

# every target below `dir` that compiles c++ with the project's common flags reuses a
# precompiled header: the tests (linking googletest) the test one, the others the plain one.
# left out: targets of another language standard or position-independent code (the pch would be
# refused), and targets that bring a heavy header of their own (skip list).
function(pushtamp_reuse_pch dir)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(NOT type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|OBJECT_LIBRARY)$" OR t MATCHES "^pushtamp_(test_)?pch$")
      continue()
    endif()
    get_target_property(std ${t} CXX_STANDARD)
    get_target_property(pic ${t} POSITION_INDEPENDENT_CODE)
    get_target_property(skip ${t} PUSHTAMP_NO_PCH)
    if((std AND NOT std EQUAL 20) OR pic OR skip)
      continue()
    endif()
    get_target_property(libs ${t} LINK_LIBRARIES)
    if(libs MATCHES "GTest::")
      target_precompile_headers(${t} REUSE_FROM pushtamp_test_pch)
    else()
      target_precompile_headers(${t} REUSE_FROM pushtamp_pch)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(d IN LISTS subdirs)
    pushtamp_reuse_pch("${d}")
  endforeach()
endfunction()
