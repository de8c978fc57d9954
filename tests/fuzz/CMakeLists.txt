# fuzz targets for the loaders of outside input (docs/FUZZING.md). each target compiles the
# loader's own sources in, so that a fuzz build instruments just those (and their small deps).
# normal build: each is a replay binary, ctest's FuzzReplay.<target>, that runs its seed corpus
# (corpus/<target>/) and regression inputs (regressions/<target>/) once.
# PUSHTAMP_FUZZ=ON (clang; scripts/fuzz): each is a libfuzzer binary.
# a plain build (no sanitizer) links the engine libraries that hold those sources (FROM) instead
# of compiling them once more: the same code, built once (docs/BENCHMARKS.md, "CI time").
set(src ${PROJECT_SOURCE_DIR})
function(pushtamp_add_fuzz name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;FROM" ${ARGN})
  set(own_sources TRUE)
  if(F_SOURCES AND NOT PUSHTAMP_SANITIZE AND NOT PUSHTAMP_FUZZ AND NOT PUSHTAMP_TSAN)
    set(own_sources FALSE)
    foreach(lib IN LISTS F_FROM)
      if(NOT TARGET ${lib})
        set(own_sources TRUE)
      endif()
    endforeach()
  endif()
  if(own_sources)
    add_executable(fuzz_${name} fuzz_${name}.cpp ${F_SOURCES})
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${F_FROM})
  endif()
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
pushtamp_add_fuzz(stream SOURCES ${src}/engine/tamp/stream.cpp LIBS pushtamp_pddl FROM pushtamp_tamp)
pushtamp_add_fuzz(scene LIBS pushtamp_scene)
pushtamp_add_fuzz(urdf LIBS pushtamp_robot)
pushtamp_add_fuzz(config
  SOURCES ${src}/engine/motion/motion_config.cpp ${src}/engine/push/push_config.cpp ${src}/ui/studio_config.cpp
          ${src}/engine/rl/config.cpp ${src}/engine/rl/cartpole.cpp ${src}/engine/rl/gridpush.cpp
          ${src}/engine/tamp/tamp_config.cpp ${src}/engine/pusher/push_env_config.cpp ${src}/engine/ros/ros_config.cpp
  LIBS pushtamp_scene pushtamp_robot pushtamp_pddl pushtamp_perception
  FROM pushtamp_motion pushtamp_push pushtamp_ui pushtamp_rl pushtamp_tamp pushtamp_pusher pushtamp_ros_io)
pushtamp_add_fuzz(script SOURCES ${src}/ui/script_parse.cpp ${src}/ui/keys.cpp ${src}/ui/gamepad.cpp FROM pushtamp_ui)
find_package(Threads REQUIRED)
pushtamp_add_fuzz(policy
  SOURCES ${src}/engine/rl/checkpoint_state.cpp ${src}/engine/rl/cartpole.cpp ${src}/engine/rl/gridpush.cpp
          ${src}/engine/rl/vec_env.cpp
  LIBS Threads::Threads FROM pushtamp_rl)
find_package(BZip2 REQUIRED)
# the bag reader alone, with librosbag (as engine/record/CMakeLists.txt builds it: gnu++17)
set_source_files_properties(${src}/engine/record/bag.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17" SKIP_PRECOMPILE_HEADERS ON)
pushtamp_add_fuzz(bag SOURCES ${src}/engine/record/bag.cpp ${src}/engine/record/bag_check.cpp
  LIBS ${ROSBAG_STORAGE_LIBRARY} ${ROSCPP_SERIALIZATION_LIBRARY} ${ROSTIME_LIBRARY} ${CPP_COMMON_LIBRARY}
       ${CONSOLE_BRIDGE_LIBRARY} ${ROSLZ4_LIBRARY} BZip2::BZip2 FROM pushtamp_record)
target_include_directories(fuzz_bag SYSTEM PRIVATE
  ${ROSBAG_INCLUDE_DIR} ${SENSOR_MSGS_INCLUDE_DIR} ${PLUGINLIB_INCLUDE_DIR} ${CLASS_LOADER_INCLUDE_DIR}
  ${RCPPUTILS_INCLUDE_DIR} ${RCUTILS_INCLUDE_DIR} ${AMENT_INDEX_CPP_INCLUDE_DIR})
# the teleop scripts: the json lines, then each action's fields (no world)
pushtamp_add_fuzz(teleop
  SOURCES ${src}/engine/teleop/teleop_script.cpp ${src}/engine/record/action_parse.cpp ${src}/engine/teleop/snapshot.cpp
  LIBS pushtamp_scene FROM pushtamp_teleop pushtamp_record)
# pushtamp dataset's progress file and the dataset's json lines
pushtamp_add_fuzz(dataset
  SOURCES ${src}/engine/pusher/dataset_progress.cpp ${src}/engine/pusher/scene_dataset.cpp
  LIBS pushtamp_scene FROM pushtamp_pusher)
# demo recordings: the bag reader as for fuzz_bag, then the recording's messages and actions
pushtamp_add_fuzz(recording
  SOURCES ${src}/engine/record/bag.cpp ${src}/engine/record/bag_check.cpp ${src}/engine/record/recording.cpp
          ${src}/engine/record/action_parse.cpp ${src}/engine/teleop/snapshot.cpp
  LIBS pushtamp_scene pushtamp_robot ${ROSBAG_STORAGE_LIBRARY} ${ROSCPP_SERIALIZATION_LIBRARY} ${ROSTIME_LIBRARY}
       ${CPP_COMMON_LIBRARY} ${CONSOLE_BRIDGE_LIBRARY} ${ROSLZ4_LIBRARY} BZip2::BZip2 FROM pushtamp_record)
target_include_directories(fuzz_recording SYSTEM PRIVATE
  ${ROSBAG_INCLUDE_DIR} ${SENSOR_MSGS_INCLUDE_DIR} ${PLUGINLIB_INCLUDE_DIR} ${CLASS_LOADER_INCLUDE_DIR}
  ${RCPPUTILS_INCLUDE_DIR} ${RCUTILS_INCLUDE_DIR} ${AMENT_INDEX_CPP_INCLUDE_DIR})
# the generator of corpus/recording/ (normal build, on demand: it links the recorder)
if(NOT PUSHTAMP_FUZZ)
  add_executable(fuzz_recording_corpus EXCLUDE_FROM_ALL make_recording_corpus.cpp)
  target_link_libraries(fuzz_recording_corpus PRIVATE pushtamp_record)
endif()
