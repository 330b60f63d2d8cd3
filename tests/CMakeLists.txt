include(GoogleTest)

# One test executable per module: every tests/<module>/*_test.cpp is part of it.
function(fingerforge_test_module name)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(NOT _srcs)
    return()
  endif()
  add_executable(${name}_tests ${_srcs})
  target_link_libraries(${name}_tests PRIVATE ${ARGN} fingerforge_test_support GTest::gtest_main fingerforge_warnings)
  target_include_directories(${name}_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60)
endfunction()

# ../shared beside the checkout holds the third-party corpus; tests skip when absent.
get_filename_component(_shared_default "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(FINGERFORGE_SHARED_DIR "${_shared_default}" CACHE PATH "The shared folder with data/objects (optional)")

add_subdirectory(support)
add_subdirectory(core)
add_subdirectory(part)
add_subdirectory(contact)
if(FINGERFORGE_HAVE_OCCT)
  add_subdirectory(cad)
endif()
add_subdirectory(grasp)
add_subdirectory(store)
add_subdirectory(design)
add_subdirectory(cli)
