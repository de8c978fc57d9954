# fuzz targets for the loaders of outside input (docs/FUZZING.md). each target compiles the
# loader's own sources in, so that a fuzz build instruments just those (and their small deps).
# normal build: each is a replay binary, ctest's FuzzReplay.<target>, that runs its seed corpus
# (corpus/<target>/) and regression inputs (regressions/<target>/) once.
# PUSHTAMP_FUZZ=ON (clang; scripts/fuzz): each is a libfuzzer binary.
set(src ${PROJECT_SOURCE_DIR})
function(pushtamp_add_fuzz name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE pushtamp_common ${F_LIBS})
  target_compile_definitions(fuzz_${name} PRIVATE
    PUSHTAMP_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests" PUSHTAMP_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  if(PUSHTAMP_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cpp)
    add_test(NAME FuzzReplay.${name}
      COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(FuzzReplay.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
endfunction()

pushtamp_add_fuzz(pddl LIBS pushtamp_pddl)
pushtamp_add_fuzz(plan LIBS pushtamp_pddl)
pushtamp_add_fuzz(stream SOURCES ${src}/engine/tamp/stream.cpp LIBS pushtamp_pddl)
pushtamp_add_fuzz(scene LIBS pushtamp_scene)
pushtamp_add_fuzz(urdf LIBS pushtamp_robot)
pushtamp_add_fuzz(config
  SOURCES ${src}/engine/motion/motion_config.cpp ${src}/engine/push/push_config.cpp ${src}/ui/studio_config.cpp
          ${src}/engine/rl/config.cpp ${src}/engine/rl/cartpole.cpp ${src}/engine/rl/gridpush.cpp
  LIBS pushtamp_scene pushtamp_robot)
