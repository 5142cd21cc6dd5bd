find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(bench_sources)
  # Built twice: on the registry, and on the registry with tests/extra_algorithms (the proof test
  # checks that an added algorithm has its benchmarks).
  add_library(imubench_bench_objects OBJECT ${bench_sources})
  target_link_libraries(imubench_bench_objects PUBLIC imubench_families imubench_synth imubench_datasets benchmark::benchmark)
  foreach(variant "" "_extra")
    add_executable(imubench_bench${variant} $<TARGET_OBJECTS:imubench_bench_objects>)
    target_link_libraries(imubench_bench${variant} PRIVATE imubench_algorithms${variant} imubench_synth imubench_datasets
                          benchmark::benchmark benchmark::benchmark_main)
  endforeach()
endif()
