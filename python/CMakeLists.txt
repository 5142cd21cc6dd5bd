# The Python module `imubench` (pybind11 from Debian's pybind11-dev; numpy and pytest from
# python3-numpy and python3-pytest). Built into build/PRESET/python/; `PYTHONPATH=build/release/python`.
# Debian's interpreter, not one earlier on PATH, so that the module matches the packages it uses.
if(NOT IMUBENCH_PIC OR IMUBENCH_SANITIZE)  # a sanitized module would need libasan preloaded into python
  message(STATUS "Python module not built (it needs IMUBENCH_PIC=ON and IMUBENCH_SANITIZE=OFF)")
  return()
endif()
find_program(IMUBENCH_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT IMUBENCH_PYTHON)
  find_program(IMUBENCH_PYTHON python3)
endif()
set(PYTHON_EXECUTABLE ${IMUBENCH_PYTHON})
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module is not built (apt-get install pybind11-dev python3-pybind11)")
  return()
endif()
# NO_EXTRAS: no link-time optimisation (its serial-compilation warning would break -Werror builds)
pybind11_add_module(imubench_python MODULE NO_EXTRAS imubench_module.cpp)
set_target_properties(imubench_python PROPERTIES OUTPUT_NAME imubench LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(imubench_python PRIVATE imubench_algorithms imubench_datasets)
add_test(NAME python_module COMMAND ${IMUBENCH_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_module PROPERTIES LABELS "cli"
                     ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;IMUBENCH_BIN=$<TARGET_FILE:imubench>;IMUBENCH_SOURCE_DIR=${IMUBENCH_SOURCE_DIR}")
