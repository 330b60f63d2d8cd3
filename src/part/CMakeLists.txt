fingerforge_module(part
  mesh.cpp
  formats.cpp
  reader_util.cpp
  stl_reader.cpp
  obj_reader.cpp
  ply_reader.cpp
  off_reader.cpp
  threemf_reader.cpp
  validation.cpp
  mass_properties.cpp
  units.cpp
  part.cpp
)
target_include_directories(fingerforge_part SYSTEM PRIVATE ${LIB3MF_PC_INCLUDE_DIRS})
target_link_libraries(fingerforge_part PUBLIC fingerforge_core PRIVATE ${LIB3MF_LIBRARY})

# STEP/IGES import is its own target so that the part model builds without OpenCASCADE.
if(FINGERFORGE_HAVE_OCCT)
  fingerforge_module(part_cad cad_import.cpp)
  target_include_directories(fingerforge_part_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(fingerforge_part_cad PUBLIC fingerforge_core PRIVATE
    TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKIGES TKXSBase TKMesh TKShHealing
    TKTopAlgo TKGeomAlgo TKGeomBase TKBRep TKG3d TKG2d TKMath TKernel)
else()
  fingerforge_module(part_cad cad_import_unavailable.cpp)
  target_link_libraries(fingerforge_part_cad PUBLIC fingerforge_core)
endif()
target_link_libraries(fingerforge_part PUBLIC fingerforge_part_cad)
