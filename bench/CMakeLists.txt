# Google Benchmarks: each reports ratios against a baseline measured in the same run.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE dyson_dynamics dyson_runtime benchmark::benchmark dyson_warnings)
endforeach()
