# One GoogleTest executable per folder; every test is labelled `unit` unless its name says it
# needs the real recordings (suite name ending in "Data" -> label `data`).
find_package(GTest REQUIRED)
include(GoogleTest)

# Files named *_data.cpp read the real recordings: they build into test_DIR_data, labelled `data`
# (the asan preset runs only `unit`).
function(imubench_add_test target label sources)
  add_executable(${target} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE IMUBENCH_SOURCE_DIR="${IMUBENCH_SOURCE_DIR}"
                             IMUBENCH_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_link_libraries(${target} PRIVATE ${ARGN} imubench_datasets GTest::gtest_main)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${label}")
endfunction()

function(imubench_test_dir dir)
  file(GLOB all CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  set(unit_sources)
  set(data_sources)
  foreach(f ${all})
    if(f MATCHES "_data\\.cpp$")
      list(APPEND data_sources ${f})
    else()
      list(APPEND unit_sources ${f})
    endif()
  endforeach()
  if(unit_sources)
    imubench_add_test(test_${dir} unit "${unit_sources}" ${ARGN})
  endif()
  if(data_sources)
    imubench_add_test(test_${dir}_data data "${data_sources}" ${ARGN})
  endif()
endfunction()

imubench_test_dir(core imubench_core)
imubench_test_dir(synth imubench_synth imubench_datasets)
imubench_test_dir(detection imubench_algorithms imubench_synth imubench_datasets)
imubench_test_dir(fusion imubench_algorithms imubench_synth imubench_datasets imubench_engine)
imubench_test_dir(calibration imubench_algorithms imubench_synth imubench_datasets)
imubench_test_dir(datasets imubench_datasets)
imubench_test_dir(engine imubench_engine imubench_algorithms)

# The command end to end (label cli: it needs the imubench binary, so the asan unit run skips it).
add_test(NAME cli_end_to_end COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:imubench> ${IMUBENCH_SOURCE_DIR})
set_tests_properties(cli_end_to_end PROPERTIES LABELS "cli")
# An algorithm is one .hpp/.cpp pair plus one registry line: tests/extra_algorithms' three reach
# `list`, a config's table and the benchmarks of the binaries built on their registry.
if(IMUBENCH_BUILD_BENCH)
  add_test(NAME extra_algorithms_proof COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/extra_algorithms/proof_test.sh
           $<TARGET_FILE:imubench_extra> $<TARGET_FILE:imubench_bench_extra>)
  set_tests_properties(extra_algorithms_proof PROPERTIES LABELS "cli")
endif()
# The synthesizer's realism bands (results/synth/realism.csv): the synthetic side recomputed.
add_test(NAME synth_realism_bands COMMAND /usr/bin/python3 ${IMUBENCH_SOURCE_DIR}/scripts/synth_realism.py --check
         --imubench $<TARGET_FILE:imubench>)
set_tests_properties(synth_realism_bands PROPERTIES LABELS "cli")
