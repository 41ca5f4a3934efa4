# `cmake --install`: the `dyson` CLI, the runtime and dynamics libraries with their headers, the
# simulators' main(), the block library, the viewer's bundle, and the CMake package
# (find_package(Dyson): Dyson::runtime, Dyson::dynamics, Dyson::dyson, dyson_add_network()).
# Every installed path is relative to the prefix, so the prefix can be moved (tests/install/).
include(CMakePackageConfigHelpers)

# The installed `dyson` finds its prefix from its own executable (compiler/driver/toolchain_layout).
# As a target, so that its build RPATH becomes INSTALL_RPATH ($ORIGIN/../lib).
install(TARGETS dyson_installed RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dyson_dynamics dyson_runtime EXPORT DysonTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS dyson_simulator_main ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(part runtime dynamics)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${part}/ DESTINATION ${DYSON_INSTALL_INCLUDEDIR}/${part}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/ DESTINATION ${DYSON_INSTALL_DATADIR}/lib
        FILES_MATCHING PATTERN "*.dnd")
if(TARGET dyson_viewer)
  install(DIRECTORY ${DYSON_VIEWER_BUILD_DIR}/ DESTINATION ${DYSON_INSTALL_DATADIR}/viewer)
endif()

install(EXPORT DysonTargets NAMESPACE Dyson:: DESTINATION ${DYSON_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/DysonConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/DysonConfig.cmake
                              INSTALL_DESTINATION ${DYSON_INSTALL_CMAKEDIR}
                              PATH_VARS CMAKE_INSTALL_BINDIR)
# 0.x releases make no promise across minor versions.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/DysonConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/DysonConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/DysonConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/DysonNetwork.cmake
        DESTINATION ${DYSON_INSTALL_CMAKEDIR})

include(${CMAKE_CURRENT_LIST_DIR}/DysonPackage.cmake)
