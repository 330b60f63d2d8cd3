# One library target per module (CONVENTIONS "The shape of the house"), under the
# umbrella fingerforge::fingerforge.
function(fingerforge_module name)
  add_library(fingerforge_${name} ${ARGN})
  add_library(fingerforge::${name} ALIAS fingerforge_${name})
  target_include_directories(fingerforge_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fingerforge_${name} PRIVATE fingerforge_warnings)
endfunction()

add_subdirectory(core)
add_subdirectory(part)
add_subdirectory(contact)
if(FINGERFORGE_HAVE_OCCT)
  add_subdirectory(cad)
endif()
add_subdirectory(grasp)
add_subdirectory(store)
add_subdirectory(design)
add_subdirectory(report)
if(FINGERFORGE_HAVE_SIM)
  add_subdirectory(sim)
endif()
add_subdirectory(pipeline)

add_library(fingerforge INTERFACE)
add_library(fingerforge::fingerforge ALIAS fingerforge)
target_link_libraries(fingerforge INTERFACE fingerforge_core fingerforge_part fingerforge_contact fingerforge_grasp fingerforge_store fingerforge_design fingerforge_report fingerforge_pipeline)
if(FINGERFORGE_HAVE_OCCT)
  target_link_libraries(fingerforge INTERFACE fingerforge_cad)
endif()
if(FINGERFORGE_HAVE_SIM)
  target_link_libraries(fingerforge INTERFACE fingerforge_sim)
endif()
