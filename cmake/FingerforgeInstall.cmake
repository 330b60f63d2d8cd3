# `cmake --install build/<preset> --prefix DIR` (issue 18 §2, docs/cpp.md): the CLI, the public
# headers (with the generated version.hpp), the static module libraries and a CMake package, so
# that another project's `find_package(fingerforge)` gets fingerforge::fingerforge and the
# per-module targets fingerforge::core … fingerforge::pipeline, with their dependencies found
# the way this build found them. tests/install builds examples/cpp against an installed tree.
include(CMakePackageConfigHelpers)

set(FINGERFORGE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fingerforge)

install(TARGETS fingerforge_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The headers of the modules this build has (cad and sim only with their libraries).
set(_ff_header_excludes)
if(NOT FINGERFORGE_HAVE_OCCT)
  list(APPEND _ff_header_excludes PATTERN cad EXCLUDE)
endif()
if(NOT FINGERFORGE_HAVE_SIM)
  # (cluster/trials.hpp: the physics across ranks, with the sim module only)
  list(APPEND _ff_header_excludes PATTERN sim EXCLUDE PATTERN trials.hpp EXCLUDE)
endif()
if(NOT FINGERFORGE_HAVE_MPI)
  list(APPEND _ff_header_excludes PATTERN cluster EXCLUDE)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/fingerforge DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" ${_ff_header_excludes})
install(FILES ${PROJECT_BINARY_DIR}/generated/fingerforge/core/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fingerforge/core)

install(EXPORT fingerforgeTargets NAMESPACE fingerforge:: DESTINATION ${FINGERFORGE_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fingerforgeConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/fingerforgeConfig.cmake
                              INSTALL_DESTINATION ${FINGERFORGE_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fingerforgeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fingerforgeConfig.cmake ${PROJECT_BINARY_DIR}/fingerforgeConfigVersion.cmake
        DESTINATION ${FINGERFORGE_INSTALL_CMAKEDIR})
