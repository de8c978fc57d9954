# cmake --install build --prefix P: the engine's libraries (static), their public headers (not
# engine/rl/internal, engine/rl/torch or *_impl.h, which name libtorch and bullet types), the
# torch plugin, assets/ and shaders/ under share/pushtamp, and a cmake package:
# find_package(pushtamp) gives pushtamp::common ... pushtamp::hybrid (pushtamp::ros with ros),
# finding what they link with find_dependency (cmake/pushtamp-config.cmake.in). docs/embedding.md
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PUSHTAMP_MODULES common distributed scene robot sim plot render perception motion execute push teleop rl pddl tamp
                     pusher hybrid record)
if(PUSHTAMP_HAVE_ROS)
  list(APPEND PUSHTAMP_MODULES ros_io ros)
endif()
set(pushtamp_install_targets)
foreach(m IN LISTS PUSHTAMP_MODULES)
  set_target_properties(pushtamp_${m} PROPERTIES EXPORT_NAME ${m})
  # the same names inside this build as outside it
  add_library(pushtamp::${m} ALIAS pushtamp_${m})
  list(APPEND pushtamp_install_targets pushtamp_${m})
endforeach()
# the installed headers need c++20 (the build sets it for itself; ros_io alone is c++17 inside)
target_compile_features(pushtamp_common INTERFACE $<INSTALL_INTERFACE:cxx_std_20>)
# libraries built with the sanitizers (scripts/test --sanitize) link only with their runtimes
if(PUSHTAMP_SANITIZE)
  target_link_options(pushtamp_common INTERFACE $<INSTALL_INTERFACE:-fsanitize=address,undefined>)
endif()

install(TARGETS ${pushtamp_install_targets} EXPORT pushtamp-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# dlopen'ed by pushtamp_rl on the first network; the package points PUSHTAMP_RL_TORCH_PLUGIN at it
install(TARGETS pushtamp_rl_torch LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/pushtamp)
set(pushtamp_header_excludes PATTERN internal EXCLUDE PATTERN torch EXCLUDE PATTERN "*_impl.h" EXCLUDE)
if(NOT PUSHTAMP_HAVE_ROS)
  list(APPEND pushtamp_header_excludes PATTERN ros EXCLUDE)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/engine/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/engine
        FILES_MATCHING PATTERN "*.h" ${pushtamp_header_excludes})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pushtamp/assets)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pushtamp/shaders)

set(PUSHTAMP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pushtamp)
install(EXPORT pushtamp-targets NAMESPACE pushtamp:: DESTINATION ${PUSHTAMP_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pushtamp-config.cmake.in
                              ${PROJECT_BINARY_DIR}/pushtamp-config.cmake
                              INSTALL_DESTINATION ${PUSHTAMP_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pushtamp-config-version.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pushtamp-config.cmake ${PROJECT_BINARY_DIR}/pushtamp-config-version.cmake
        DESTINATION ${PUSHTAMP_CMAKE_DIR})
