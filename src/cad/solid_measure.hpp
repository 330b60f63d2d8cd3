#pragma once
// SolidInfo of an exact solid (fingerforge/cad/solid.hpp), measured one way for every solid
// the cad module builds.
#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS_Shape.hxx>

#include "fingerforge/cad/solid.hpp"

namespace fingerforge::cad_detail {

inline SolidInfo measure_solid(const TopoDS_Shape& shape) {
  SolidInfo info;
  info.valid = BRepCheck_Analyzer(shape).IsValid();
  for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) ++info.solids;
  for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) ++info.faces;
  GProp_GProps props;
  BRepGProp::VolumeProperties(shape, props);
  info.volume_mm3 = props.Mass();
  const gp_Pnt c = props.CentreOfMass();
  info.com_mm = Vec3(c.X(), c.Y(), c.Z());
  Bnd_Box box;
  BRepBndLib::AddOptimal(shape, box, /*useTriangulation=*/false, /*useShapeTolerance=*/false);
  double x0 = 0, y0 = 0, z0 = 0, x1 = 0, y1 = 0, z1 = 0;
  box.Get(x0, y0, z0, x1, y1, z1);
  info.bbox_mm.min = Vec3(x0, y0, z0);
  info.bbox_mm.max = Vec3(x1, y1, z1);
  return info;
}

}  // namespace fingerforge::cad_detail
