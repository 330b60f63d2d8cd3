// The finger solids (issue 6 items 1 and 2): a base plate, the tips, and a mount, in
// the finger frame F of fingerforge/cad/finger.hpp. All builders are deterministic.
//
// A tip is a vertical prism whose section is the contact half-cylinder of radius r in
// front (its apex line at x = 0) with a straight stem back into the plate when h_t > r,
// or just the part of the circle in front of the plate when h_t ≤ r. The section's arc
// is two arcs meeting at the apex, so the apex line is an edge of the solid and a
// vertex column of every tessellation: the contact line is in the mesh exactly.
#include "cad/finger_shape.hpp"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <ElCLib.hxx>
#include <Standard_Failure.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "fingerforge/core/error.hpp"

namespace fingerforge::detail {

namespace {

TopoDS_Shape box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), gp_Pnt(x1, y1, z1)).Shape();
}

// A cylinder of diameter d along `dir` from `p` over `length`.
TopoDS_Shape rod(const gp_Pnt& p, const gp_Dir& dir, double d, double length) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(p, dir), d / 2.0, length).Shape();
}

// One tip at lateral offset u with its apex line at x = x_apex, standing h_t proud of the base
// face, from z0 up by `height`. `x_back` is where the section closes inside the base plate
// (behind the base face).
TopoDS_Shape make_tip(double u, double x_apex, double r, double h_t, double x_back, double z0, double height) {
  const gp_Circ circle(gp_Ax2(gp_Pnt(x_apex - r, u, z0), gp::DZ(), gp::DX()), r);  // angle 0 at the apex
  const double back = x_back - x_apex;  // x_back from the apex
  const auto at = [&](double angle) { return BRepBuilderAPI_MakeVertex(ElCLib::Value(angle, circle)).Vertex(); };
  const TopoDS_Vertex apex = at(0.0);
  BRepBuilderAPI_MakeWire wire;
  if (h_t > r) {
    // Half-cylinder on a straight stem: the flanks at y = u ± r run back to x_back.
    const TopoDS_Vertex lo = at(-std::numbers::pi / 2), hi = at(std::numbers::pi / 2);
    const TopoDS_Vertex lo_back = BRepBuilderAPI_MakeVertex(gp_Pnt(x_back, u - r, z0)).Vertex();
    const TopoDS_Vertex hi_back = BRepBuilderAPI_MakeVertex(gp_Pnt(x_back, u + r, z0)).Vertex();
    wire.Add(BRepBuilderAPI_MakeEdge(lo_back, lo).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(circle, lo, apex).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(circle, apex, hi).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(hi, hi_back).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(hi_back, lo_back).Edge());
  } else if (back <= -2.0 * r) {
    // The whole circle stands in front of x_back: two half circles through the apex.
    const TopoDS_Vertex back = at(std::numbers::pi);
    wire.Add(BRepBuilderAPI_MakeEdge(circle, back, apex).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(circle, apex, back).Edge());
  } else {
    // The circle cut by the chord x = x_back.
    const double a = std::acos(std::clamp((back + r) / r, -1.0, 1.0));
    const TopoDS_Vertex lo = at(-a), hi = at(a);
    wire.Add(BRepBuilderAPI_MakeEdge(circle, lo, apex).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(circle, apex, hi).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(hi, lo).Edge());
  }
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(wire.Wire(), /*OnlyPlane=*/true).Face();
  return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, height)).Shape();
}

// One Boolean operation (BRepAlgoAPI_Fuse or _Cut) of `first` with every tool at once, in one
// thread (the same bytes on every run); InputError `failure` when OpenCASCADE fails.
template <class Op>
TopoDS_Shape boolean_all(const TopoDS_Shape& first, const std::vector<TopoDS_Shape>& tools_in, const char* failure) {
  if (tools_in.empty()) return first;
  TopTools_ListOfShape args, tools;
  args.Append(first);
  for (const TopoDS_Shape& s : tools_in) tools.Append(s);
  Op op;
  op.SetArguments(args);
  op.SetTools(tools);
  op.SetRunParallel(false);
  op.Build();
  if (!op.IsDone()) throw InputError(failure);
  return op.Shape();
}

TopoDS_Shape fuse_all(const TopoDS_Shape& first, const std::vector<TopoDS_Shape>& rest) {
  return boolean_all<BRepAlgoAPI_Fuse>(first, rest, "the finger's fuse failed");
}

TopoDS_Shape cut_all(const TopoDS_Shape& first, const std::vector<TopoDS_Shape>& tools) {
  return boolean_all<BRepAlgoAPI_Cut>(first, tools, "the finger's mount holes could not be cut");
}

}  // namespace

TopoDS_Shape make_finger_shape(const FingerDesign& design, int finger) {
  if (finger != 1 && finger != 2) {
    throw InputError("finger " + std::to_string(finger) + ": expected finger 1 (one tip) or 2 (two tips)");
  }
  const FingerShape& g = design.shape;
  const std::vector<Tip>& tips = g.finger_tips(finger);
  const std::vector<double> offsets = g.tip_offsets_F(finger);
  const double h_t = design.shape.tip_depth;
  const double r = g.tip_radius;
  const double x_face = -h_t;  // the base face
  const double x_plate_back = -h_t - g.base_width;
  const double x_mid = -h_t - g.base_width / 2.0;  // where added pieces close inside the plate
  const double z_bottom = -g.tip_height / 2.0;
  const double z_datum = z_bottom + g.base_height;
  const double half_l = g.base_length / 2.0;
  try {
    const TopoDS_Shape plate = box(x_plate_back, -half_l, z_bottom, x_face, half_l, z_datum);
    std::vector<TopoDS_Shape> pieces;
    // The shape's tips, each at its offset in F with its apex tips[i].depth in front of the base face.
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      pieces.push_back(make_tip(offsets[i], tips[i].depth - h_t, r, tips[i].depth, x_mid, z_bottom, g.tip_height));
    }

    std::vector<TopoDS_Shape> holes;
    if (g.mount == FingerMount::franka) {
      const double half_w = kFrankaBlockWidth / 2.0;
      const double x_front = std::max(-kFrankaBlockFront, x_mid);
      const double x_back = -kFrankaBlockBack;
      pieces.push_back(box(x_back, -half_w, z_datum - kFrankaBlockHeight, x_front, half_w, z_datum));
      const double z = z_datum - kFrankaScrewBelowDatum;
      for (double y : {-kFrankaScrewLateral, kFrankaScrewLateral}) {
        const double x_start = std::min(x_back, x_plate_back) - 1.0;
        // Counterbore from the back face to the stock seat, clearance hole on through the base face.
        holes.push_back(rod(gp_Pnt(x_start, y, z), gp::DX(), kFrankaCounterbore, -kFrankaScrewSeat - x_start));
        holes.push_back(rod(gp_Pnt(x_start, y, z), gp::DX(), kFrankaScrewHole, x_face + 1.0 - x_start));
      }
    } else {
      const FlatMount& f = g.flat;
      const double x_back = x_plate_back - f.plate_depth;
      const double z_under = z_datum - f.plate_thickness;
      pieces.push_back(box(x_back, -half_l, z_under, x_face, half_l, z_datum));
      const double x_centre = x_plate_back - f.plate_depth / 2.0;
      for (int j = 0; j < f.bolts_depth; ++j) {
        const double x = x_centre + (j - (f.bolts_depth - 1) / 2.0) * f.bolt_pitch_depth;
        for (int i = 0; i < f.bolts_lateral; ++i) {
          const double y = (i - (f.bolts_lateral - 1) / 2.0) * f.bolt_pitch_lateral;
          holes.push_back(rod(gp_Pnt(x, y, z_under - 1.0), gp::DZ(), f.bolt_hole_diameter, f.plate_thickness + 2.0));
          if (f.counterbore_diameter > 0.0) {
            holes.push_back(
                rod(gp_Pnt(x, y, z_under - 1.0), gp::DZ(), f.counterbore_diameter, f.counterbore_depth + 1.0));
          }
        }
      }
    }
    return cut_all(fuse_all(plate, pieces), holes);
  } catch (const Standard_Failure& e) {
    throw InputError("finger " + std::to_string(finger) + ": OpenCASCADE failed building the solid (" +
                     e.DynamicType()->Name() + ": " + e.GetMessageString() + ")");
  }
}

}  // namespace fingerforge::detail
