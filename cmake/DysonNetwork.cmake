# dyson_add_network(TARGET FILE.dnd [SYSTEM NAME] [IMPORT_DIRS DIR...])
#
# Compiles a DND system into C++ at build time (`dyson emit`) and adds it to TARGET, which then
# links Dyson::runtime. The generated file defines the network's class and dyson_make_network()
# (runtime/network.hpp), a global function, so a program holds one network. `dyson emit --depfile` lists the DND
# file, every file it imports and the plants' models, so an edit to any of them emits again; an
# error in them fails the build with dyson's `file:line:col: error:` messages. Relative paths are
# taken from the current source directory; IMPORT_DIRS are searched before $DYSON_PATH and the
# block library, as `dyson -I` does.
function(dyson_add_network target file)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "SYSTEM" "IMPORT_DIRS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "dyson_add_network: unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT TARGET ${target})
    message(FATAL_ERROR "dyson_add_network: '${target}' is not a target")
  endif()
  cmake_path(ABSOLUTE_PATH file BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} NORMALIZE
             OUTPUT_VARIABLE source)
  get_target_property(existing ${target} DYSON_NETWORK)
  if(existing)
    message(FATAL_ERROR "dyson_add_network: '${target}' already holds the network of ${existing}; "
                        "each defines dyson_make_network(), so a program holds one")
  endif()
  set_target_properties(${target} PROPERTIES DYSON_NETWORK ${source})
  cmake_path(GET source STEM name)
  set(options)
  if(arg_SYSTEM)
    list(APPEND options --system ${arg_SYSTEM})
    string(APPEND name "_${arg_SYSTEM}")
  endif()
  foreach(dir IN LISTS arg_IMPORT_DIRS)
    cmake_path(ABSOLUTE_PATH dir BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} NORMALIZE)
    list(APPEND options -I ${dir})
  endforeach()
  set(output_dir ${CMAKE_CURRENT_BINARY_DIR}/dyson_networks/${target})
  set(output ${output_dir}/${name}.cpp)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${output_dir}
    COMMAND Dyson::dyson emit ${source} ${options} -o ${output} --depfile ${output}.d
    DEPENDS ${source} Dyson::dyson
    DEPFILE ${output}.d
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Compiling the DND system of ${file} (dyson emit)"
    VERBATIM)
  # Generated code is Dyson's responsibility, not the user's warning flags' (as in `dyson build`).
  set_source_files_properties(${output} PROPERTIES GENERATED TRUE COMPILE_OPTIONS -w)
  target_sources(${target} PRIVATE ${output})
  target_link_libraries(${target} PRIVATE Dyson::runtime)
endfunction()
