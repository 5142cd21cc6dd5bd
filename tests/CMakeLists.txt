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
  # GoogleTest and Eigen parsed once per test executable: half of a small test file's compile time.
  target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <Eigen/Dense> <vector> <string> <map> <filesystem>)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${label}")
  set_property(GLOBAL APPEND PROPERTY IMUBENCH_${label}_TEST_TARGETS ${target})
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

# run --with and compare end to end on a thesis config (orient_synthetic --quick), with the rank diagrams.
add_test(NAME cli_compare COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/compare_test.sh $<TARGET_FILE:imubench> ${IMUBENCH_SOURCE_DIR})
set_tests_properties(cli_compare PROPERTIES LABELS "cli")

# The tables' statistics (experiments/engine/statistics.hpp) against scipy.stats on fixed vectors:
# stats_probe answers JSON requests, the pytest compares (label cli: it runs python3 with scipy).
add_executable(stats_probe stats/stats_probe.cpp)
target_link_libraries(stats_probe PRIVATE imubench_engine nlohmann_json::nlohmann_json)
add_test(NAME statistics_vs_scipy COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/stats)
set_tests_properties(statistics_vs_scipy PROPERTIES LABELS "cli" ENVIRONMENT "STATS_PROBE=$<TARGET_FILE:stats_probe>")

# Input and output outside the repository: the bad-input reproducers, correct's round trip in every
# unit, score of a file of known error, --frame/--euler (label cli, like cli_end_to_end).
add_test(NAME cli_io COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/io_test.sh $<TARGET_FILE:imubench> ${IMUBENCH_SOURCE_DIR})
set_tests_properties(cli_io PROPERTIES LABELS "cli")

# Issue 16's campaign of bad inputs and faults (tests/campaign/campaign.py, about 600 cases, 40 s on
# 2 cores): fails on any crash, hang, silent garbage or lost data (label cli: it runs the binary).
add_test(NAME campaign COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/campaign/campaign.py $<TARGET_FILE:imubench> ${IMUBENCH_SOURCE_DIR})
set_tests_properties(campaign PROPERTIES LABELS "cli" TIMEOUT 600)

# Fuzz targets for the CSV, .mat and MODEL.json readers and the config (TOML) parser (tests/fuzz). By default each links the
# seeded mutation driver, which ctest runs for a fixed number of mutants (the time limit is only a
# cap), labelled unit and fuzz: the asan preset runs them under ASan + UBSan. The .mat target's
# seeds are the v5 files: mutants of a v7.3 file reach a heap-use-after-free inside Debian's HDF5
# (H5O__attr_open_by_name, under matio's Mat_VarReadNextInfo), which no check of ours can prevent.
# With clang, -DIMUBENCH_LIBFUZZER=ON builds libFuzzer executables instead (configure the whole
# tree with CXX=clang++; run e.g. `fuzz_csv -max_total_time=600 SEED_DIR`).
option(IMUBENCH_LIBFUZZER "Build the fuzz targets with clang's libFuzzer" OFF)
file(GLOB fuzz_seeds_csv CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/*.csv ${CMAKE_CURRENT_SOURCE_DIR}/data/*.txt)
file(GLOB fuzz_seeds_mat CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/*.mat)
list(FILTER fuzz_seeds_mat EXCLUDE REGEX "v73")
file(GLOB fuzz_seeds_model CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/*.json)
file(GLOB fuzz_seeds_config CONFIGURE_DEPENDS ${IMUBENCH_SOURCE_DIR}/experiments/configs/*.toml
     ${IMUBENCH_SOURCE_DIR}/experiments/configs/*/*.toml ${CMAKE_CURRENT_SOURCE_DIR}/configs/*.toml)
set(fuzz_mutants_csv 20000)
set(fuzz_mutants_mat 2000)
set(fuzz_mutants_model 20000)
set(fuzz_mutants_config 2000)
set(fuzz_lib_csv imubench_datasets)
set(fuzz_lib_mat imubench_datasets)
set(fuzz_lib_model imubench_datasets)
set(fuzz_lib_config imubench_engine imubench_algorithms)
foreach(reader csv mat model config)
  if(IMUBENCH_LIBFUZZER)
    add_executable(fuzz_${reader} fuzz/fuzz_${reader}.cpp)
    target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${reader} fuzz/fuzz_${reader}.cpp fuzz/mutation_driver.cpp)
    add_test(NAME fuzz_${reader} COMMAND fuzz_${reader} ${fuzz_seeds_${reader}} --iterations ${fuzz_mutants_${reader}} --seconds 100)
    set_tests_properties(fuzz_${reader} PROPERTIES LABELS "unit;fuzz" TIMEOUT 300)
  endif()
  target_include_directories(fuzz_${reader} PRIVATE ${IMUBENCH_SOURCE_DIR})
  target_compile_definitions(fuzz_${reader} PRIVATE IMUBENCH_SOURCE_DIR="${IMUBENCH_SOURCE_DIR}")
  target_link_libraries(fuzz_${reader} PRIVATE ${fuzz_lib_${reader}})
  set_property(GLOBAL APPEND PROPERTY IMUBENCH_unit_TEST_TARGETS fuzz_${reader})
endforeach()

# What scripts/test.sh builds: `unit_tests` (every executable of a unit-labelled test, which the
# asan preset runs under the sanitizers) and `data_tests` (the executables of the data-labelled ones).
get_property(unit_targets GLOBAL PROPERTY IMUBENCH_unit_TEST_TARGETS)
get_property(data_targets GLOBAL PROPERTY IMUBENCH_data_TEST_TARGETS)
add_custom_target(unit_tests DEPENDS ${unit_targets})
add_custom_target(data_tests DEPENDS ${data_targets})
add_custom_target(cli_test_tools DEPENDS stats_probe)
# the list test.sh checks its two passes against (each unit executable built in one of them)
string(REPLACE ";" "\n" unit_list "${unit_targets}")
file(WRITE ${CMAKE_BINARY_DIR}/unit_test_targets.txt "${unit_list}\n")

# The data manifest against the shared copies (label data: skipped without the data root, except
# under CI=true). scripts/fetch_data.sh downloads the same files where there is a network.
add_test(NAME data_manifest COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/data_manifest_test.sh ${IMUBENCH_SOURCE_DIR})
set_tests_properties(data_manifest PROPERTIES LABELS "data")

# The installed CMake package: cmake --install into a scratch prefix, then a project outside the
# tree (tests/package/consumer) builds with find_package(imubench) and runs a filter and a detector.
add_test(NAME package_consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/consumer_test.sh ${CMAKE_BINARY_DIR} ${IMUBENCH_SOURCE_DIR})
set_tests_properties(package_consumer PROPERTIES LABELS "cli" TIMEOUT 600)
