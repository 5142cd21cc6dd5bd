# Install rules and the CMake package: `cmake --install build/release --prefix P` installs the
# algorithm libraries with their headers (P/include/imubench/algorithms/...), the imubench command,
# and P/lib/cmake/imubench/imubenchConfig.cmake with the targets imubench::core, ::calibration,
# ::detection, ::fusion, ::families (all four) and ::algorithms (the registry over them). A consumer:
#   find_package(imubench REQUIRED)
#   target_link_libraries(app PRIVATE imubench::algorithms)
# tests/package/consumer is such a project, built by the package_consumer test.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(IMUBENCH_FAMILIES_FROM)  # the families are another build's archives: nothing to install here
  return()
endif()
set(IMUBENCH_EXPORTED imubench_core imubench_calibration imubench_detection imubench_fusion imubench_families imubench_algorithms)
# Position-independent code, so that the static libraries also link into shared objects (the Python
# module, a user's plugin); OFF builds neither the module nor PIC (a faster local rebuild).
option(IMUBENCH_PIC "Build the libraries position-independent (needed by the Python module)" ON)
if(IMUBENCH_PIC)
  foreach(t ${IMUBENCH_EXPORTED} imubench_datasets imubench_workspace)
    get_target_property(type ${t} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    endif()
  endforeach()
endif()
foreach(t ${IMUBENCH_EXPORTED})
  string(REPLACE "imubench_" "" short ${t})
  set_target_properties(${t} PROPERTIES EXPORT_NAME ${short})
  # Headers are included as "algorithms/..." from the source root, or from include/imubench once installed.
  set_property(TARGET ${t} PROPERTY INTERFACE_INCLUDE_DIRECTORIES
               "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>" "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/imubench>")
endforeach()

install(TARGETS ${IMUBENCH_EXPORTED} EXPORT imubenchTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS imubench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY algorithms/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/imubench/algorithms FILES_MATCHING PATTERN "*.hpp")
install(EXPORT imubenchTargets NAMESPACE imubench:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/imubench)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/imubenchConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/imubenchConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/imubench)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/imubenchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/imubenchConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/imubenchConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/imubench)
install(FILES LICENSE CITATION.cff DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/imubench)
