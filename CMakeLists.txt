cmake_minimum_required(VERSION 3.25)
# C only because LLVM's CMake package (compiler/jit/) probes its dependencies with the C compiler.
project(dyson VERSION 0.1.0 DESCRIPTION "DND block diagrams compiled to robot simulators" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Sanitize: AddressSanitizer + UndefinedBehaviorSanitizer on all of Dyson's code, any UB fatal
# (`bash scripts/test.sh --sanitize` builds it in build-sanitize/ and runs the suite there).
# Simulators that `dyson build` compiles get the same -fsanitize flags (compiler/CMakeLists.txt).
set(DYSON_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
                          -fno-sanitize-recover=undefined)
# DYSON_FUZZ (clang only, with Sanitize): libFuzzer's coverage instrumentation on all of Dyson's
# code, and the fuzz targets of tests/fuzz/ built as libFuzzer programs (scripts/fuzz.sh).
option(DYSON_FUZZ "Build the libFuzzer targets (clang, Sanitize build type)" OFF)
if(DYSON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CMAKE_BUILD_TYPE STREQUAL "Sanitize")
    message(FATAL_ERROR "DYSON_FUZZ needs clang and CMAKE_BUILD_TYPE=Sanitize (scripts/fuzz.sh)")
  endif()
  list(APPEND DYSON_SANITIZER_FLAGS -fsanitize=fuzzer-no-link)
endif()
string(JOIN " " sanitizer_flags ${DYSON_SANITIZER_FLAGS})
# -g1: line tables only (sanitizer reports name file:line), a faster compile and link than -g.
set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -g1 ${sanitizer_flags}" CACHE STRING "" FORCE)
foreach(kind EXE SHARED MODULE)
  set(CMAKE_${kind}_LINKER_FLAGS_SANITIZE "${sanitizer_flags}" CACHE STRING "" FORCE)
endforeach()
# Part libraries are shared so that `dyson build` links a simulator in a fraction of a second.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_BUILD_RPATH_USE_ORIGIN OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Warnings as errors on the project's own code only (not on generated simulators or dependencies).
add_library(dyson_warnings INTERFACE)
target_compile_options(dyson_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                -Wno-sign-conversion -Werror)
# GCC 12 reports -Wrestrict wrongly on std::string concatenation at -O2/-O3 (GCC bug 105329).
target_compile_options(dyson_warnings INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
# GCC 12 at the Sanitize build's -O1 reports std::regex's own std::function members as maybe
# uninitialized (inside libstdc++'s _State); the Release build keeps the warning as an error.
target_compile_options(dyson_warnings INTERFACE
                       $<$<AND:$<CXX_COMPILER_ID:GNU>,$<CONFIG:Sanitize>>:-Wno-maybe-uninitialized>)

# The install tree (cmake/DysonInstall.cmake): headers under include/dyson (as `runtime/...` and
# `dynamics/...`, the paths Dyson's own code includes them by), the block library and the viewer
# under share/dyson.
include(GNUInstallDirs)
set(DYSON_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/dyson)
set(DYSON_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/dyson)
set(DYSON_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Dyson)

# The parts, in dependency order: the compiler checks plant bindings against dynamics models,
# and the `dyson` tool (cli/) drives the compiler and serves the viewer's bundle.
foreach(part dynamics runtime viewer compiler cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

include(cmake/DysonInstall.cmake)

option(DYSON_BUILD_TESTS "Build the test suite" ON)
if(DYSON_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

option(DYSON_BUILD_BENCHMARKS "Build the benchmarks" ON)
if(DYSON_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
