# The `dyson` command-line tool (issue 26 moved it out of compiler/): the command line and the
# commands that are not the compiler's own job: running in process through the JIT (jit_run),
# `run --watch`, `dynamics`, `diff` (trace_compare/), sweeps (sweep/) and showing recordings (view/).

# Showing recordings: the web server (Boost.Beast), the page, headless Chromium and ffmpeg.
add_library(dyson_view STATIC
  view/browser_session.cpp
  view/http_server.cpp
  view/movie.cpp
  view/viewer_page.cpp)
target_include_directories(dyson_view PUBLIC ${PROJECT_SOURCE_DIR})
# viewer_page finds the viewer's bundle through the compiler's toolchain layout.
target_link_libraries(dyson_view PUBLIC dyson_compiler dyson_runtime nlohmann_json::nlohmann_json
                                 PRIVATE Boost::headers fmt::fmt dyson_warnings)
add_dependencies(dyson_view dyson_viewer)

# `dyson diff`: comparing two traces with a tube (csv-compare's); `dyson test` will reuse it.
add_library(dyson_trace_compare STATIC
  trace_compare/trace_table.cpp
  trace_compare/tube.cpp)
target_include_directories(dyson_trace_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dyson_trace_compare PRIVATE fmt::fmt dyson_warnings)

# `dyson sweep`: grids of training runs on every core and, under mpirun or srun, on every rank.
# Open MPI's C API (Debian: libopenmpi-dev), from C++ without the deprecated C++ bindings; only
# sweep/dispatch.cpp sees it.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(dyson_sweep STATIC
  sweep/cell_runner.cpp
  sweep/dispatch.cpp
  sweep/grid.cpp
  sweep/results_file.cpp
  sweep/success_table.cpp
  sweep/sweep.cpp)
target_include_directories(dyson_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dyson_sweep PUBLIC dyson_compiler dyson_runtime
                                  PRIVATE MPI::MPI_CXX fmt::fmt nlohmann_json::nlohmann_json
                                          dyson_warnings)

# The CLI's code once, linked twice: `dyson` of the build tree (build/bin/dyson), and the one
# `cmake --install` installs (installed/dyson), which differs only in its toolchain layout
# (compiler/driver/toolchain_layout.hpp).
set(cli_libraries dyson_compiler dyson_jit dyson_sweep dyson_trace_compare dyson_view CLI11::CLI11
                  nlohmann_json::nlohmann_json fmt::fmt)
add_library(dyson_cli OBJECT main.cpp diff_command.cpp dynamics_command.cpp jit_run.cpp sweep_command.cpp
                             view_command.cpp watch_command.cpp)
target_link_libraries(dyson_cli PRIVATE ${cli_libraries} dyson_warnings)
add_executable(dyson $<TARGET_OBJECTS:dyson_cli>)
target_link_libraries(dyson PRIVATE ${cli_libraries})
set_target_properties(dyson PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_executable(dyson_installed $<TARGET_OBJECTS:dyson_installed_layout> $<TARGET_OBJECTS:dyson_cli>)
target_link_libraries(dyson_installed PRIVATE ${cli_libraries})
cmake_path(RELATIVE_PATH CMAKE_INSTALL_FULL_LIBDIR BASE_DIRECTORY ${CMAKE_INSTALL_FULL_BINDIR}
           OUTPUT_VARIABLE libdir_from_bindir)
set_target_properties(dyson_installed PROPERTIES
  OUTPUT_NAME dyson RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/installed
  INSTALL_RPATH "$ORIGIN/${libdir_from_bindir}")
