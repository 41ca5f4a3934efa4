# Fuzz targets: each <name>_fuzz.cpp defines LLVMFuzzerTestOneInput over one kind of input that
# users load, with its committed, minimized seed corpus in corpus/<name>/ (README.md).
# - A fuzz build (DYSON_FUZZ: clang, libFuzzer, ASan + UBSan; scripts/fuzz.sh) links them as
#   libFuzzer programs; CTest runs each for DYSON_FUZZ_SECONDS (test fuzz.<name>).
# - Any other build links them with replay_main.cpp, and CTest feeds them the committed corpus
#   (test fuzz.<name>.corpus), so every input that once broke Dyson stays a regression test.
set(DYSON_FUZZ_SECONDS 20 CACHE STRING "Length in seconds of CTest's short run of each fuzz target")
# A fixed seed makes CTest's short runs reproducible: a failure in CI recurs on any machine that
# gets as far. Campaigns (scripts/fuzz.sh TARGET SECONDS) draw a new seed each time, to explore.
set(DYSON_FUZZ_SEED 1 CACHE STRING "libFuzzer seed of CTest's short runs")
add_custom_target(dyson_fuzzers)

function(dyson_fuzz_target name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBRARIES")
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp)
    return()  # a target being written
  endif()
  add_executable(fuzz_${name} ${name}_fuzz.cpp ${arg_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${arg_LIBRARIES} dyson_warnings)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE DYSON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(dyson_fuzzers fuzz_${name})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(DYSON_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    # New inputs go to the build tree's corpus, never into the committed one; crashes to artifacts/.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
    set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name})
    file(MAKE_DIRECTORY ${work} ${artifacts})
    add_test(NAME fuzz.${name}
             COMMAND fuzz_${name} -seed=${DYSON_FUZZ_SEED} -max_total_time=${DYSON_FUZZ_SECONDS} -timeout=5
                     -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${artifacts}/
                     ${work} ${corpus})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz
                         TIMEOUT 600 ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1")
  else()
    target_sources(fuzz_${name} PRIVATE replay_main.cpp)
    add_test(NAME fuzz.${name}.corpus COMMAND fuzz_${name} ${corpus})
    set_tests_properties(fuzz.${name}.corpus PROPERTIES LABELS fuzz)
  endif()
endfunction()

dyson_fuzz_target(dnd_text LIBRARIES dyson_compiler)
dyson_fuzz_target(dnd_programs SOURCES dnd_generator.cpp LIBRARIES dyson_compiler)
dyson_fuzz_target(urdf LIBRARIES dyson_dynamics)
dyson_fuzz_target(terrain LIBRARIES dyson_dynamics)
# `dyson dynamics` is compiled into the dyson executable, not a library: the target compiles it.
dyson_fuzz_target(dynamics_state SOURCES ${PROJECT_SOURCE_DIR}/cli/dynamics_command.cpp
                  LIBRARIES dyson_dynamics CLI11::CLI11 nlohmann_json::nlohmann_json)
dyson_fuzz_target(checkpoint LIBRARIES dyson_runtime)
dyson_fuzz_target(recording LIBRARIES dyson_runtime)
dyson_fuzz_target(run_options LIBRARIES dyson_runtime CLI11::CLI11)
dyson_fuzz_target(sweep_results LIBRARIES dyson_sweep)
