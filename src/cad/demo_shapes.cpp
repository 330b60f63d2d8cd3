// The demo parts as parametric OpenCASCADE solids. Dimensions are chosen so that the
// boxes of the first three match the paper's Table 2 and their PLA masses come near its
// weights (docs/demo-parts.md has the numbers). All builders are deterministic.
#include "cad/demo_shapes.hpp"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Tool.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <Geom_TrimmedCurve.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Wire.hxx>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "fingerforge/core/error.hpp"

namespace fingerforge::detail {

namespace {

constexpr double kPi = std::numbers::pi;

struct P2 {
  double x, y;
};

TopoDS_Shape cylinder(double x, double y, double z0, double r, double h) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z0), gp::DZ()), r, h).Shape();
}

TopoDS_Shape box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), gp_Pnt(x1, y1, z1)).Shape();
}

TopoDS_Shape rotated_z(const TopoDS_Shape& s, double angle_rad) {
  gp_Trsf t;
  t.SetRotation(gp_Ax1(gp::Origin(), gp::DZ()), angle_rad);
  return BRepBuilderAPI_Transform(s, t, /*copy=*/true).Shape();
}

TopoDS_Shape fuse(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  BRepAlgoAPI_Fuse op(a, b);
  FF_ASSERT(op.IsDone(), "demo part: boolean fuse failed");
  return op.Shape();
}

TopoDS_Shape cut(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  BRepAlgoAPI_Cut op(a, b);
  FF_ASSERT(op.IsDone(), "demo part: boolean cut failed");
  return op.Shape();
}

// Merges the faces and edges that the booleans split (a cylinder cut by a box, ...).
TopoDS_Shape unify(const TopoDS_Shape& s) {
  ShapeUpgrade_UnifySameDomain u(s, /*UnifyEdges=*/true, /*UnifyFaces=*/true, /*ConcatBSplines=*/false);
  u.Build();
  return u.Shape();
}

// The planar face bounded by a closed wire, swept from z0 up by h.
TopoDS_Shape extrude(const TopoDS_Wire& wire, double z0, double h) {
  BRepBuilderAPI_MakeFace face(wire, /*OnlyPlane=*/true);
  FF_ASSERT(face.IsDone(), "demo part: profile face failed");
  gp_Trsf up;
  up.SetTranslation(gp_Vec(0, 0, z0));
  const TopoDS_Shape placed = BRepBuilderAPI_Transform(face.Face(), up, true).Shape();
  return BRepPrimAPI_MakePrism(placed, gp_Vec(0, 0, h)).Shape();
}

TopoDS_Wire polygon(const std::vector<P2>& pts) {
  BRepBuilderAPI_MakePolygon poly;
  for (const P2& p : pts) poly.Add(gp_Pnt(p.x, p.y, 0));
  poly.Close();
  FF_ASSERT(poly.IsDone(), "demo part: polygon failed");
  return poly.Wire();
}

// Rounds the vertical straight edges of `s` that stand at one of the given (x, y)
// points (within 1e-6 mm) with radius r.
TopoDS_Shape fillet_vertical_edges(const TopoDS_Shape& s, const std::vector<P2>& at, double r) {
  BRepFilletAPI_MakeFillet fillet(s);
  int added = 0;
  TopTools_IndexedMapOfShape edges;  // each edge once (an explorer meets it once per face)
  TopExp::MapShapes(s, TopAbs_EDGE, edges);
  for (int i = 1; i <= edges.Extent(); ++i) {
    const TopoDS_Edge& edge = TopoDS::Edge(edges(i));
    const gp_Pnt a = BRep_Tool::Pnt(TopExp::FirstVertex(edge));
    const gp_Pnt b = BRep_Tool::Pnt(TopExp::LastVertex(edge));
    if (std::abs(a.X() - b.X()) > 1e-9 || std::abs(a.Y() - b.Y()) > 1e-9 || std::abs(a.Z() - b.Z()) < 1e-6) continue;
    for (const P2& p : at) {
      if (std::hypot(a.X() - p.x, a.Y() - p.y) < 1e-6) {
        fillet.Add(r, edge);
        ++added;
        break;
      }
    }
  }
  FF_ASSERT(added == static_cast<int>(at.size()), "demo part: fillet edges not found");
  fillet.Build();
  FF_ASSERT(fillet.IsDone(), "demo part: fillet failed");
  return fillet.Shape();
}

// Intersections of circle (c1, r1) and circle (c2, r2).
std::pair<P2, P2> circle_intersections(P2 c1, double r1, P2 c2, double r2) {
  const double dx = c2.x - c1.x, dy = c2.y - c1.y;
  const double d = std::hypot(dx, dy);
  const double a = (r1 * r1 - r2 * r2 + d * d) / (2 * d);
  const double h = std::sqrt(r1 * r1 - a * a);
  const P2 m{c1.x + a * dx / d, c1.y + a * dy / d};
  return {{m.x - h * dy / d, m.y + h * dx / d}, {m.x + h * dy / d, m.y - h * dx / d}};
}

TopoDS_Shape the_solid(const TopoDS_Shape& s) {
  TopoDS_Shape solid;
  int n = 0;
  for (TopExp_Explorer e(s, TopAbs_SOLID); e.More(); e.Next()) {
    solid = e.Current();
    ++n;
  }
  FF_ASSERT(n == 1, "demo part: expected exactly one solid");
  return solid;
}

// (1) Twin-bore compressor housing, after the paper's object 1: the outline of two
// overlapping circles (the rotor bores of a twin-screw air end) with a bolt lug on each
// side of the waist; two overlapping blind bores from the top, shaft holes through the
// floor. Origin: bottom face, on the axis of the first bore.
TopoDS_Shape housing() {
  constexpr double R = 46.0;            // outer radius of each lobe
  constexpr double d = 55.0;            // bore centre distance: y extent 2R + d = 147
  constexpr double H = 28.0;            // height
  constexpr double lug_x = 41.0;        // bolt lug centre, |x|
  constexpr double lug_r = 11.0;        // lug end radius: x extent 2(lug_x + lug_r) = 104
  constexpr double bolt_r = 4.25;       // M8 clearance
  constexpr double bore_r = 30.0;       // overlapping bores (2·bore_r > d)
  constexpr double bore_depth = 14.4;   // blind, from the top
  constexpr double shaft_r = 8.0;
  constexpr double fillet_r = 3.0;      // where a lug meets a lobe (concave)
  constexpr double yw = d / 2;          // the waist

  TopoDS_Shape s = fuse(cylinder(0, 0, 0, R, H), cylinder(0, d, 0, R, H));
  s = fuse(s, box(-lug_x, yw - lug_r, 0, lug_x, yw + lug_r, H));
  s = fuse(s, cylinder(lug_x, yw, 0, lug_r, H));
  s = fuse(s, cylinder(-lug_x, yw, 0, lug_r, H));
  s = unify(s);
  std::vector<P2> junctions;
  for (const double sx : {1.0, -1.0}) {
    const auto [a, b] = circle_intersections({0, 0}, R, {sx * lug_x, yw}, lug_r);
    const auto [c, e] = circle_intersections({0, d}, R, {sx * lug_x, yw}, lug_r);
    for (const P2& p : {a, b, c, e}) {
      // keep the intersections on the outside of the other lobe
      const double other = p.y < yw ? std::hypot(p.x, p.y - d) : std::hypot(p.x, p.y);
      if (other > R) junctions.push_back(p);
    }
  }
  s = fillet_vertical_edges(s, junctions, fillet_r);
  s = cut(s, cylinder(lug_x, yw, -1, bolt_r, H + 2));
  s = cut(s, cylinder(-lug_x, yw, -1, bolt_r, H + 2));
  s = cut(s, fuse(cylinder(0, 0, H - bore_depth, bore_r, bore_depth + 1),
                  cylinder(0, d, H - bore_depth, bore_r, bore_depth + 1)));
  s = cut(s, cylinder(0, 0, -1, shaft_r, H + 2));
  s = cut(s, cylinder(0, d, -1, shaft_r, H + 2));
  return the_solid(unify(s));
}

// (2) Bearing cover, after the paper's object 2: a round body with three bolt lobes at
// 120°, a low raised boss ring on top, a shaft hole and a bearing recess from below.
// Origin: bottom face, on the bearing axis.
TopoDS_Shape cover() {
  constexpr double R = 44.5;            // body radius: y from −R
  constexpr double lobe_a = 48.5;       // lobe (bolt) centre distance
  constexpr double lobe_r = 10.0;       // y to lobe_a + lobe_r = 58.5; x ±(lobe_a·cos30° + lobe_r) = ±52
  constexpr double H = 27.0;            // body height
  constexpr double boss_r = 30.0;
  constexpr double boss_h = 4.0;        // top at 31
  constexpr double bolt_r = 4.25;
  constexpr double shaft_r = 12.0;
  constexpr double recess_r = 24.0;      // a 6204 bearing: 47 mm outside, 14 mm wide
  constexpr double recess_depth = 14.0;
  constexpr double fillet_r = 4.0;      // lobe sides meet the body (concave)

  TopoDS_Shape s = cylinder(0, 0, 0, R, H);
  std::vector<P2> junctions;
  for (int k = 0; k < 3; ++k) {
    const double ang = kPi / 2 + 2 * kPi * k / 3;
    TopoDS_Shape lobe = fuse(box(0, -lobe_r, 0, lobe_a, lobe_r, H), cylinder(lobe_a, 0, 0, lobe_r, H));
    s = fuse(s, rotated_z(lobe, ang));
    // the lobe's straight sides (offset ±lobe_r from its axis) meet the body circle
    const double t = std::sqrt(R * R - lobe_r * lobe_r);
    for (const double side : {1.0, -1.0}) {
      const double c = std::cos(ang), sn = std::sin(ang);
      junctions.push_back({t * c - side * lobe_r * sn, t * sn + side * lobe_r * c});
    }
  }
  s = unify(s);
  s = fillet_vertical_edges(s, junctions, fillet_r);
  s = fuse(s, cylinder(0, 0, H, boss_r, boss_h));
  for (int k = 0; k < 3; ++k) {
    const double ang = kPi / 2 + 2 * kPi * k / 3;
    s = cut(s, cylinder(lobe_a * std::cos(ang), lobe_a * std::sin(ang), -1, bolt_r, H + 2));
  }
  s = cut(s, cylinder(0, 0, -1, shaft_r, H + boss_h + 2));
  s = cut(s, cylinder(0, 0, -1, recess_r, recess_depth + 1));
  return the_solid(unify(s));
}

// (3) After the paper's object 3: a 10 mm plate whose outline is an irregular convex
// pentagon with no two sides parallel (the closest pair is 16° apart), so flat
// fingertips find no parallel opposing faces; one hole. Origin: the corner at (0, 0).
TopoDS_Shape skew_plate() {
  const std::vector<P2> outline = {{0, 0}, {69, 6}, {62, 41}, {28, 48}, {3, 35}};
  TopoDS_Shape s = extrude(polygon(outline), 0, 10);
  s = cut(s, cylinder(30, 22, -1, 5, 12));
  return the_solid(unify(s));
}

// (4) A C-shaped clip: a slot from the +x side that opens into a wider round pocket,
// so the side contour is concave with an undercut (a line can cross the part four
// times). Rounded outer corners. Origin: the corner at (0, 0).
TopoDS_Shape clip() {
  constexpr double L = 80, W = 50, H = 18;
  constexpr double slot_w = 24, slot_x = 30;   // slot from x = slot_x to the +x face
  constexpr double pocket_r = 15;              // wider than the slot: the undercut
  constexpr double corner_r = 6;
  TopoDS_Shape s = box(0, 0, 0, L, W, H);
  s = fillet_vertical_edges(s, {{0, 0}, {L, 0}, {L, W}, {0, W}}, corner_r);
  s = cut(s, box(slot_x, W / 2 - slot_w / 2, -1, L + 1, W / 2 + slot_w / 2, H + 1));
  s = cut(s, cylinder(slot_x, W / 2, -1, pocket_r, H + 2));
  return the_solid(unify(s));
}

// (5) A five-lobed rosette (gear-like): convex lobe arcs joined tangentially by concave
// valley arcs, so the side contour's normal turns continuously through concave parts.
// Centre hole. Origin: bottom face, on the axis.
TopoDS_Shape rosette() {
  constexpr int n = 5;
  constexpr double c = 30, r1 = 12, r2 = 8, H = 16, hole_r = 8;
  const double half = kPi / n;
  // valley circle centre distance: tangent to both neighbouring lobe circles
  const double c2 = c * std::cos(half) + std::sqrt((r1 + r2) * (r1 + r2) - c * c * std::sin(half) * std::sin(half));
  auto at = [](double rad, double ang) { return gp_Pnt(rad * std::cos(ang), rad * std::sin(ang), 0); };
  auto toward = [](const gp_Pnt& from, const gp_Pnt& to, double dist) {
    gp_Vec v(from, to);
    v.Normalize();
    return from.Translated(v * dist);
  };
  // The tangent points, each computed once and shared by the two arcs that meet there,
  // so the outline closes exactly.
  std::vector<TopoDS_Vertex> lobe_in(n), lobe_out(n);
  std::vector<gp_Pnt> lobe_in_p(n), lobe_out_p(n);
  for (int k = 0; k < n; ++k) {
    const double a = kPi / 2 + 2 * kPi * k / n;  // lobe k; valley k follows it at a + half
    const gp_Pnt L = at(c, a);
    lobe_in_p[k] = toward(L, at(c2, a - half), r1);
    lobe_out_p[k] = toward(L, at(c2, a + half), r1);
    lobe_in[k] = BRepBuilderAPI_MakeVertex(lobe_in_p[k]).Vertex();
    lobe_out[k] = BRepBuilderAPI_MakeVertex(lobe_out_p[k]).Vertex();
  }
  BRepBuilderAPI_MakeWire wire;
  for (int k = 0; k < n; ++k) {
    const double a = kPi / 2 + 2 * kPi * k / n;
    const int next = (k + 1) % n;
    Handle(Geom_TrimmedCurve) lobe = GC_MakeArcOfCircle(lobe_in_p[k], at(c + r1, a), lobe_out_p[k]).Value();
    Handle(Geom_TrimmedCurve) valley =
        GC_MakeArcOfCircle(lobe_out_p[k], at(c2 - r2, a + half), lobe_in_p[next]).Value();
    wire.Add(BRepBuilderAPI_MakeEdge(lobe, lobe_in[k], lobe_out[k]).Edge());
    wire.Add(BRepBuilderAPI_MakeEdge(valley, lobe_out[k], lobe_in[next]).Edge());
  }
  FF_ASSERT(wire.IsDone(), "demo part: rosette outline failed");
  TopoDS_Shape s = extrude(wire.Wire(), 0, H);
  s = cut(s, cylinder(0, 0, -1, hole_r, H + 2));
  return the_solid(unify(s));
}

}  // namespace

TopoDS_Shape make_demo_shape(const std::string& name) {
  if (name == "housing") return housing();
  if (name == "cover") return cover();
  if (name == "skew_plate") return skew_plate();
  if (name == "clip") return clip();
  if (name == "rosette") return rosette();
  FF_ASSERT(false, "make_demo_shape: unknown demo part (callers check the name)");
  return {};
}

}  // namespace fingerforge::detail
