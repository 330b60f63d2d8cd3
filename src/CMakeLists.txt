# One library target per module (CONVENTIONS "The shape of the house"), under the
# umbrella fingerforge::fingerforge; each is installed and exported as fingerforge::<module>
# (cmake/FingerforgeInstall.cmake, docs/cpp.md). src/ is the module's private include path:
# nothing outside src/ gets it, so a public header that needs a private one fails to compile
# in the tests, the CLI and the installed package's consumer.
function(fingerforge_module name)
  add_library(fingerforge_${name} ${ARGN})
  add_library(fingerforge::${name} ALIAS fingerforge_${name})
  set_target_properties(fingerforge_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(fingerforge_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # Our warnings are for our own build, not for the package's users.
  target_link_libraries(fingerforge_${name} PRIVATE $<BUILD_INTERFACE:fingerforge_warnings>)
  install(TARGETS fingerforge_${name} EXPORT fingerforgeTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# The modules in dependency order (docs/development.md "Layout"); cad and sim only when their
# libraries are here. tests/ walks the same list for its suites.
set(FINGERFORGE_MODULES core part contact)
if(FINGERFORGE_HAVE_OCCT)
  list(APPEND FINGERFORGE_MODULES cad)
endif()
list(APPEND FINGERFORGE_MODULES grasp store design report)
if(FINGERFORGE_HAVE_SIM)
  list(APPEND FINGERFORGE_MODULES sim)
endif()
list(APPEND FINGERFORGE_MODULES pipeline)
if(FINGERFORGE_HAVE_MPI)
  list(APPEND FINGERFORGE_MODULES cluster)
endif()
set(FINGERFORGE_MODULES ${FINGERFORGE_MODULES} PARENT_SCOPE)

add_library(fingerforge INTERFACE)
add_library(fingerforge::fingerforge ALIAS fingerforge)
install(TARGETS fingerforge EXPORT fingerforgeTargets)
foreach(_module IN LISTS FINGERFORGE_MODULES)
  add_subdirectory(${_module})
  target_link_libraries(fingerforge INTERFACE fingerforge_${_module})
endforeach()
