# install_tests: `cmake --install` into a temporary prefix that is then moved, and projects of a
# user's built against it (find_package(Dyson), dyson_add_network()); the Debian package.
add_executable(install_tests install_test.cpp debian_package_test.cpp)
target_link_libraries(install_tests PRIVATE GTest::gtest_main dyson_warnings)
target_include_directories(install_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(install_tests PRIVATE
  DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  DYSON_BINARY_DIR="${PROJECT_BINARY_DIR}"
  DYSON_VERSION="${PROJECT_VERSION}"
  DYSON_GIT_REVISION="${DYSON_GIT_REVISION}"
  DYSON_CMAKE="${CMAKE_COMMAND}"
  DYSON_CPACK="${CMAKE_CPACK_COMMAND}"
  DYSON_MAKE_PROGRAM="${CMAKE_MAKE_PROGRAM}"
  DYSON_CXX="${CMAKE_CXX_COMPILER}"
  DYSON_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  # For tests/support/dyson_run.hpp (its trace reader).
  DYSON_EXECUTABLE="$<TARGET_FILE:dyson>"
  DYSON_TEST_CACHE_DIR="${CMAKE_BINARY_DIR}/dyson-cache"
  # A user's project against a sanitized Dyson compiles and links with its -fsanitize flags.
  DYSON_SANITIZER_FLAGS="$<$<CONFIG:Sanitize>:${sanitizer_flags}>"
  # -g: the debug information names the source files, so the install tree holds their paths.
  $<$<CONFIG:Sanitize,Debug,RelWithDebInfo>:DYSON_DEBUG_INFO>)
# They install what the build made: everything `cmake --install` copies must exist.
add_dependencies(install_tests dyson dyson_installed dyson_simulator_main)
if(TARGET dyson_viewer)
  add_dependencies(install_tests dyson_viewer)
endif()
# One install per test process, shared by the tests of a suite: run them as one CTest test, not
# discovered one by one (each would install again). Serial: cpack and the installs are I/O-heavy.
add_test(NAME install_tests COMMAND install_tests)
set_tests_properties(install_tests PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
