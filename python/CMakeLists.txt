# import pushtamp: pybind11 bindings over the engine's public headers (docs/python.md).
# the package is laid out in build/python/pushtamp (the .py files copied beside the extension),
# so PYTHONPATH=build/python python3 -c 'import pushtamp' works from the build tree.
# debian's interpreter (/usr/bin/python3: numpy, torch, pytest) unless Python3_EXECUTABLE says
# otherwise; a pyenv python3 first on PATH is not the one the module is built for
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the python the module is built for")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# pybind11 takes the interpreter found above (its FindPython mode)
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "PUSHTAMP_PYTHON: pybind11 not found (scripts/setup installs debian's pybind11-dev), "
                      "or configure with -DPUSHTAMP_PYTHON=OFF")
endif()
message(STATUS "pushtamp: python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

# for tests/python: where the package is built and which python runs it
set(PUSHTAMP_PYTHON_DIR "${CMAKE_CURRENT_BINARY_DIR}" CACHE INTERNAL "where the pushtamp package is built")
set(PUSHTAMP_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE INTERNAL "the python the module is built for")

# one translation unit per part of the api, so they compile in parallel (no unity batch)
pybind11_add_module(pushtamp_python MODULE NO_EXTRAS
  src/module.cpp
  src/convert.cpp
  src/scene.cpp
  src/push.cpp
  src/solver.cpp
  src/pushers.cpp
  src/push_env.cpp
  src/hybrid.cpp
  src/policy.cpp
)
set_target_properties(pushtamp_python PROPERTIES
  OUTPUT_NAME _core
  UNITY_BUILD OFF
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/pushtamp")
target_include_directories(pushtamp_python PRIVATE ${PROJECT_SOURCE_DIR})
# the bindings are glue over the engine's libraries (built -O3): -O1 compiles them in 60 % of
# -O3's time (the binding templates' code generation is most of it; docs/python.md, "build")
target_compile_options(pushtamp_python PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
target_link_libraries(pushtamp_python PRIVATE pushtamp_scene pushtamp_sim pushtamp_perception pushtamp_push
  pushtamp_tamp pushtamp_pusher pushtamp_hybrid pushtamp_rl nlohmann_json::nlohmann_json)
# the engine's symbols stay inside the module
target_link_options(pushtamp_python PRIVATE -Wl,--exclude-libs,ALL)

# the pure-python part of the package, copied beside the extension
file(GLOB pushtamp_python_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/pushtamp/*.py")
set(copied)
foreach(f IN LISTS pushtamp_python_files)
  get_filename_component(n "${f}" NAME)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/pushtamp/${n}")
  add_custom_command(OUTPUT "${out}" COMMAND ${CMAKE_COMMAND} -E copy_if_different "${f}" "${out}"
                     DEPENDS "${f}" COMMENT "python/pushtamp/${n}")
  list(APPEND copied "${out}")
endforeach()
add_custom_target(pushtamp_python_files ALL DEPENDS ${copied})
add_dependencies(pushtamp_python pushtamp_python_files)
