include(GoogleTest)

# One test executable per module: every tests/<module>/*_test.cpp is part of it.
#   fingerforge_test_module(NAME [FIRST gtest-filter] libraries...)
# FIRST names the module's long tests (a gtest filter): ctest starts them before the others
# (COST), so that on a fresh machine, with no timings from an earlier run, the longest tests
# do not start last and run alone while the other core idles.
function(fingerforge_test_module name)
  cmake_parse_arguments(PARSE_ARGV 1 _ff "" "FIRST" "")
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(NOT _srcs)
    return()
  endif()
  add_executable(${name}_tests ${_srcs})
  target_link_libraries(${name}_tests PRIVATE ${_ff_UNPARSED_ARGUMENTS} fingerforge_test_support GTest::gtest_main
                                              fingerforge_warnings)
  target_include_directories(${name}_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # not src/: tests use the public headers
  if(_ff_FIRST)
    gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${_ff_FIRST}" PROPERTIES COST 1000)
    gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${_ff_FIRST}")
  else()
    gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# ../shared beside the checkout holds the third-party corpus; tests skip when absent.
get_filename_component(_shared_default "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(FINGERFORGE_SHARED_DIR "${_shared_default}" CACHE PATH "The shared folder with data/objects (optional)")

add_subdirectory(support)
# One suite per module that has one (FINGERFORGE_MODULES, src/CMakeLists.txt).
foreach(_module IN LISTS FINGERFORGE_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_module}/CMakeLists.txt)
    add_subdirectory(${_module})
  endif()
endforeach()
add_subdirectory(cli)
add_subdirectory(install)   # find_package(fingerforge) from an installed tree
add_subdirectory(fuzz)
