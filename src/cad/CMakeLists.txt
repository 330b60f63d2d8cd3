# OpenCASCADE solid modelling: the demo parts and the finger solids, their export, and
# the finger preview (Cairo: OCCT renders only through GLX).
fingerforge_module(cad
  demo_parts.cpp
  demo_shapes.cpp
  iges_export.cpp
  step_export.cpp
  finger_settings.cpp
  finger_shape.cpp
  finger_measure.cpp
  finger_preview.cpp
  finger_files.cpp
  robot.cpp
)
target_include_directories(fingerforge_cad SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(fingerforge_cad PUBLIC fingerforge_part fingerforge_core PRIVATE nlohmann_json::nlohmann_json
  PkgConfig::CAIRO
  TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKIGES TKXSBase TKMesh TKPrim TKBO TKBool TKFillet TKOffset TKFeat
  TKShHealing TKTopAlgo TKGeomAlgo TKGeomBase TKBRep TKG3d TKG2d TKMath TKernel)
