# OpenCASCADE solid modelling: the demo parts (and, later, the finger solids).
fingerforge_module(cad
  demo_parts.cpp
  demo_shapes.cpp
  iges_export.cpp
  step_export.cpp
)
target_include_directories(fingerforge_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(fingerforge_cad PUBLIC fingerforge_part fingerforge_core PRIVATE nlohmann_json::nlohmann_json
  TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKIGES TKXSBase TKMesh TKPrim TKBO TKBool TKFillet TKOffset TKFeat
  TKShHealing TKTopAlgo TKGeomAlgo TKGeomBase TKBRep TKG3d TKG2d TKMath TKernel)
