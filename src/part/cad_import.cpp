// STEP and IGES import through OpenCASCADE (SPEC §1, issue 2 items 5 and 6).
//
// The file is transferred in the session unit, which we pin to mm; every solid, in its
// placed position (assembly instances included), is tessellated at the requested
// chordal and angular deflection and becomes part of one triangle mesh. A file with
// surfaces but no solid is sewn first, and a warning says what came of it.
//
// Welding. BRepMesh discretises every edge once and both faces of the edge reuse those
// nodes, so in OCCT 7.6 the nodes of a shared edge are bitwise equal in the two faces'
// triangulations (checked on the corpus: 0 mismatches). We do not rely on that alone:
// inside one body, nodes are merged through the topology (the k-th node of edge E's
// polygon on face A is the k-th node of E's polygon on face B, seams and degenerate
// edges included), guarded by a distance check, and then by exact coordinate equality.
// Bodies are never welded to each other, so touching solids of an assembly stay apart.
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Reader.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>
#include <system_error>
#include <unordered_map>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/io.hpp"
#include "fingerforge/core/text.hpp"
#include "fingerforge/part/cad_import.hpp"

namespace fingerforge {

bool cad_import_available() { return true; }

namespace {

namespace fs = std::filesystem;

// Sewing tolerances tried in turn, as fractions of the model's box diagonal: the first
// that leaves no free edge wins; otherwise the one that leaves the fewest. The largest
// (1e-4 · diagonal, 0.01 mm on a 100 mm part) stays far below any deliberate feature.
constexpr double kSewingRelTolerances[] = {1e-6, 1e-5, 1e-4};

// Two nodes that the topology says are one are merged only if they are this close
// (relative to the box diagonal, or the edge's own tolerance if larger).
constexpr double kTopologicalWeldRelTolerance = 1e-6;

// XSTEP keeps its parameters in process-wide statics and OCCT's default messenger is
// global, so transfers are serialised; meshing the transferred shape runs unlocked.
std::mutex& xstep_mutex() {
  static std::mutex m;
  return m;
}

// Called with xstep_mutex held. The controllers define the static parameters; only
// after that can the session unit be set (SetCVal of an undefined name is a no-op).
void prepare_xstep_session() {
  static bool done = false;
  if (!done) {
    // OCCT prints transfer statistics to stdout through its default messenger.
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    STEPControl_Controller::Init();
    IGESControl_Controller::Init();
    done = true;
  }
  // Re-asserted on every read: another component (a writer) may have changed it.
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
}

const char* status_name(IFSelect_ReturnStatus s) {
  switch (s) {
    case IFSelect_RetVoid: return "RetVoid: nothing was read";
    case IFSelect_RetDone: return "RetDone";
    case IFSelect_RetError: return "RetError: the data could not be interpreted";
    case IFSelect_RetFail: return "RetFail: reading failed";
    case IFSelect_RetStop: return "RetStop: reading was stopped";
  }
  return "unknown";
}


void check_options(const ReadOptions& o, const std::string& source) {
  if (!(std::isfinite(o.chordal_deflection_mm) && o.chordal_deflection_mm > 0.0)) {
    throw InputError(source + ": chordal_deflection_mm must be a positive number of mm, got " +
                     std::to_string(o.chordal_deflection_mm));
  }
  if (!(std::isfinite(o.angular_deflection_rad) && o.angular_deflection_rad > 0.0 &&
        o.angular_deflection_rad <= std::numbers::pi)) {
    throw InputError(source + ": angular_deflection_rad must be in (0, pi], got " +
                     std::to_string(o.angular_deflection_rad));
  }
}

template <class Reader>
TopoDS_Shape transfer(Reader& reader, const fs::path& path, const char* kind) {
  const std::string source = path.string();
  const IFSelect_ReturnStatus st = reader.ReadFile(source.c_str());
  if (st != IFSelect_RetDone) {
    throw InputError(source + ": not a readable " + kind + " file (reader status " + status_name(st) + ")");
  }
  if (reader.NbRootsForTransfer() <= 0) {
    throw InputError(source + ": the " + kind + " file contains no transferable shape (0 roots)");
  }
  reader.TransferRoots();
  if (reader.NbShapes() <= 0) {
    throw InputError(source + ": none of the " + kind + " file's " + std::to_string(reader.NbRootsForTransfer()) +
                     " roots could be transferred to a shape");
  }
  TopoDS_Shape shape = reader.OneShape();
  if (shape.IsNull()) throw InputError(source + ": the " + kind + " file gave an empty shape");
  return shape;
}

std::size_t count(const TopoDS_Shape& s, TopAbs_ShapeEnum what, TopAbs_ShapeEnum avoid = TopAbs_SHAPE) {
  std::size_t n = 0;
  for (TopExp_Explorer e(s, what, avoid); e.More(); e.Next()) ++n;
  return n;
}

double box_diagonal(const TopoDS_Shape& s) {
  Bnd_Box box;
  BRepBndLib::Add(s, box);
  if (box.IsVoid()) return 0.0;
  return std::sqrt(box.SquareExtent());
}

std::string format_g(double v) {
  std::ostringstream ss;
  ss.precision(3);
  ss << v;
  return ss.str();
}

// The bodies to mesh: the file's solids, or, when it has none, its faces sewn into
// shells (closed shells become solids).
struct Bodies {
  std::vector<TopoDS_Shape> shapes;
  Warnings warnings;
};

Bodies solids_of(const TopoDS_Shape& shape, const std::string& source) {
  Bodies out;
  for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) out.shapes.push_back(e.Current());
  const std::size_t free_faces = count(shape, TopAbs_FACE, TopAbs_SOLID);
  if (free_faces > 0) {
    out.warnings.push_back({"free_surfaces", source + ": " + plural(free_faces, "face", "faces") +
                                                 " outside the file's " + plural(out.shapes.size(), "solid", "solids") +
                                                 " were ignored (construction or reference surfaces)"});
  }
  return out;
}

Bodies sew_faces(const TopoDS_Shape& shape, const std::string& source) {
  const std::size_t faces = count(shape, TopAbs_FACE);
  if (faces == 0) {
    throw InputError(source + ": the file has no solid and no surface (" + plural(count(shape, TopAbs_EDGE), "edge", "edges") +
                     ", " + plural(count(shape, TopAbs_VERTEX), "vertex", "vertices") + "): nothing to grasp");
  }
  const double diag = box_diagonal(shape);
  TopoDS_Shape best;
  int best_free = -1;
  double best_tol = 0.0;
  double max_tol = 0.0;
  for (const double rel : kSewingRelTolerances) {
    const double tol = rel * diag;
    max_tol = tol;
    BRepBuilderAPI_Sewing sewing(tol);
    for (TopExp_Explorer e(shape, TopAbs_FACE); e.More(); e.Next()) sewing.Add(e.Current());
    sewing.Perform();
    const int free_edges = sewing.NbFreeEdges();
    if (best_free < 0 || free_edges < best_free) {
      best = sewing.SewedShape();
      best_free = free_edges;
      best_tol = tol;
    }
    if (free_edges == 0) break;
  }

  Bodies out;
  std::size_t closed = 0;
  std::size_t open = 0;
  for (TopExp_Explorer e(best, TopAbs_SHELL); e.More(); e.Next()) {
    const TopoDS_Shell& shell = TopoDS::Shell(e.Current());
    if (BRep_Tool::IsClosed(shell)) {
      BRepBuilderAPI_MakeSolid make(shell);
      if (make.IsDone()) {
        TopoDS_Solid solid = make.Solid();
        BRepLib::OrientClosedSolid(solid);  // outward faces whatever the file's orientation
        out.shapes.push_back(solid);
        ++closed;
        continue;
      }
    }
    out.shapes.push_back(shell);
    ++open;
  }
  // Faces that joined no shell are bodies of their own (open).
  const std::size_t loose = count(best, TopAbs_FACE, TopAbs_SHELL);
  if (loose > 0) {
    BRep_Builder builder;
    TopoDS_Compound c;
    builder.MakeCompound(c);
    for (TopExp_Explorer e(best, TopAbs_FACE, TopAbs_SHELL); e.More(); e.Next()) builder.Add(c, e.Current());
    out.shapes.push_back(c);
    ++open;
  }

  std::string into;
  if (closed > 0) into += plural(closed, "closed solid", "closed solids");
  if (open > 0) into += std::string(into.empty() ? "" : " and ") + plural(open, "open shell", "open shells");
  std::string msg = source + ": the file has only surfaces (" + plural(faces, "face", "faces") +
                    ", no solid); they were sewn into " + into + " with " +
                    plural(static_cast<std::size_t>(best_free), "free edge", "free edges") +
                    " remaining (sewing tolerance " + format_g(best_tol) + " mm";
  if (best_free > 0) msg += "; tolerances up to " + format_g(max_tol) + " mm did no better";
  msg += ")";
  if (open > 0) {
    msg += "; the surface stayed open (a face is missing or does not meet its neighbours), so it does not "
           "bound a volume";
  }
  out.warnings.push_back({"sewn", msg});
  return out;
}

// Union-find over the nodes of one body.
struct Dsu {
  std::vector<std::uint32_t> parent;
  std::uint32_t add() {
    parent.push_back(static_cast<std::uint32_t>(parent.size()));
    return parent.back();
  }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a) {
      parent[a] = parent[parent[a]];
      a = parent[a];
    }
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the earlier node represents
  }
};

struct CoordKey {
  std::uint64_t x, y, z;
  bool operator==(const CoordKey&) const = default;
};
struct CoordKeyHash {
  std::size_t operator()(const CoordKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ULL;
    h ^= k.y + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    h ^= k.z + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};
CoordKey coord_key(const Vec3& p) {
  CoordKey k{};
  const double x = p.x() == 0.0 ? 0.0 : p.x();  // -0 and +0 are one point
  const double y = p.y() == 0.0 ? 0.0 : p.y();
  const double z = p.z() == 0.0 ? 0.0 : p.z();
  std::memcpy(&k.x, &x, 8);
  std::memcpy(&k.y, &y, 8);
  std::memcpy(&k.z, &z, 8);
  return k;
}

struct MeshStats {
  std::size_t faces_without_triangulation = 0;
};

// Appends one body's triangulation to `out`, welded inside the body.
void append_body(const TopoDS_Shape& body, double weld_tol, TriangleMesh& out, MeshStats& stats) {
  TopTools_IndexedMapOfShape edges;
  TopExp::MapShapes(body, TopAbs_EDGE, edges);
  // Per edge: the node count of its polygon and the body node of each polygon position.
  std::vector<std::vector<std::uint32_t>> edge_nodes(static_cast<std::size_t>(edges.Extent()) + 1);

  std::vector<Vec3> pos;
  Dsu dsu;
  struct Tri {
    std::uint32_t a, b, c;
  };
  std::vector<Tri> tris;

  for (TopExp_Explorer fe(body, TopAbs_FACE); fe.More(); fe.Next()) {
    const TopoDS_Face& face = TopoDS::Face(fe.Current());
    const TopAbs_Orientation ori = face.Orientation();
    if (ori == TopAbs_INTERNAL || ori == TopAbs_EXTERNAL) continue;  // not part of the boundary
    TopLoc_Location loc;
    const Handle(Poly_Triangulation)& tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
      ++stats.faces_without_triangulation;
      continue;
    }
    const gp_Trsf trsf = loc.Transformation();
    const auto base = static_cast<std::uint32_t>(pos.size());
    for (Standard_Integer i = 1; i <= tri->NbNodes(); ++i) {
      const gp_Pnt p = tri->Node(i).Transformed(trsf);
      pos.emplace_back(p.X(), p.Y(), p.Z());
      dsu.add();
    }
    // Topological weld along the face's edges.
    for (TopExp_Explorer ee(face, TopAbs_EDGE); ee.More(); ee.Next()) {
      const TopoDS_Edge& edge = TopoDS::Edge(ee.Current());
      const Handle(Poly_PolygonOnTriangulation)& poly = BRep_Tool::PolygonOnTriangulation(edge, tri, loc);
      if (poly.IsNull()) continue;  // the coordinate weld below still applies
      const Standard_Integer n = poly->NbNodes();
      const TColStd_Array1OfInteger& idx = poly->Nodes();
      auto node_at = [&](Standard_Integer k) { return base + static_cast<std::uint32_t>(idx(idx.Lower() + k) - 1); };
      if (BRep_Tool::Degenerated(edge)) {
        for (Standard_Integer k = 1; k < n; ++k) dsu.unite(node_at(0), node_at(k));
        continue;
      }
      const int eid = edges.FindIndex(edge);
      if (eid <= 0) continue;
      auto& shared = edge_nodes[static_cast<std::size_t>(eid)];
      if (shared.empty()) {
        for (Standard_Integer k = 0; k < n; ++k) shared.push_back(node_at(k));
        continue;
      }
      if (static_cast<Standard_Integer>(shared.size()) != n) continue;  // different discretisations
      const double tol = std::max(weld_tol, 2.0 * BRep_Tool::Tolerance(edge));
      for (Standard_Integer k = 0; k < n; ++k) {
        const std::uint32_t a = shared[static_cast<std::size_t>(k)];
        const std::uint32_t b = node_at(k);
        if ((pos[a] - pos[b]).norm() <= tol) dsu.unite(a, b);
      }
    }
    const bool flip = (ori == TopAbs_REVERSED) != trsf.IsNegative();
    for (Standard_Integer t = 1; t <= tri->NbTriangles(); ++t) {
      Standard_Integer n1 = 0, n2 = 0, n3 = 0;
      tri->Triangle(t).Get(n1, n2, n3);
      if (flip) std::swap(n2, n3);
      tris.push_back({base + static_cast<std::uint32_t>(n1 - 1), base + static_cast<std::uint32_t>(n2 - 1),
                      base + static_cast<std::uint32_t>(n3 - 1)});
    }
  }

  // Exact coordinate weld inside the body (nodes of edges without a polygon).
  std::unordered_map<CoordKey, std::uint32_t, CoordKeyHash> by_coord;
  by_coord.reserve(pos.size());
  for (std::uint32_t i = 0; i < pos.size(); ++i) {
    const auto [it, inserted] = by_coord.emplace(coord_key(pos[i]), i);
    if (!inserted) dsu.unite(it->second, i);
  }

  std::vector<std::uint32_t> out_index(pos.size(), UINT32_MAX);
  for (std::uint32_t i = 0; i < pos.size(); ++i) {
    const std::uint32_t r = dsu.find(i);
    if (out_index[r] == UINT32_MAX) {
      out_index[r] = static_cast<std::uint32_t>(out.vertices.size());
      out.vertices.push_back(pos[r]);
    }
    out_index[i] = out_index[r];
  }
  for (const Tri& t : tris) {
    const std::uint32_t a = out_index[t.a], b = out_index[t.b], c = out_index[t.c];
    // Collapsed by the weld (at a cone apex or sphere pole): not a face of the solid.
    if (a == b || b == c || a == c) continue;
    out.triangles.push_back({a, b, c});
  }
}

RawGeometry shape_to_geometry(const TopoDS_Shape& shape, const std::string& source, const ReadOptions& options) {
  const bool has_solid = count(shape, TopAbs_SOLID) > 0;
  Bodies bodies = has_solid ? solids_of(shape, source) : sew_faces(shape, source);

  RawGeometry raw;
  raw.units_in_mm = true;
  raw.bodies = bodies.shapes.size();
  raw.warnings = std::move(bodies.warnings);

  BRep_Builder builder;
  TopoDS_Compound all;
  builder.MakeCompound(all);
  for (const auto& b : bodies.shapes) builder.Add(all, b);

  // Faces meshed in parallel (issue 16: the nut of the corpus 0.30 -> 0.22 s). Each face is
  // meshed on its own from the shared edge discretisation and the triangles are gathered in
  // the faces' topological order below, so the mesh is the serial one: checked on every
  // STEP and IGES file of the corpus and the demo (tests/cad/cad_import_test.cpp, CadMeshing).
  BRepMesh_IncrementalMesh mesher(all, options.chordal_deflection_mm, /*isRelative=*/false,
                                  options.angular_deflection_rad, options.parallel_meshing);
  const double weld_tol = kTopologicalWeldRelTolerance * box_diagonal(all);
  MeshStats stats;
  for (const auto& b : bodies.shapes) append_body(b, weld_tol, raw.mesh, stats);

  if (stats.faces_without_triangulation > 0) {
    raw.warnings.push_back({"tessellation", source + ": OpenCASCADE could not tessellate " +
                                                plural(stats.faces_without_triangulation, "face", "faces") +
                                                "; the mesh has holes there"});
  }
  if (raw.mesh.triangles.empty()) {
    throw InputError(source + ": the shape could not be tessellated (no triangles from " +
                     plural(count(all, TopAbs_FACE), "face", "faces") + ")");
  }
  return raw;
}

template <class Reader>
RawGeometry read_cad(const fs::path& path, const ReadOptions& options, const char* kind) {
  const std::string source = path.string();
  require_regular_file(path, "a part file", false);
  check_options(options, source);
  try {
    TopoDS_Shape shape;
    {
      std::lock_guard lock(xstep_mutex());
      prepare_xstep_session();
      Reader reader;
      prepare_xstep_session();  // the reader's constructor may re-initialise the statics
      shape = transfer(reader, path, kind);
    }
    return shape_to_geometry(shape, source, options);
  } catch (const Standard_Failure& e) {
    throw InputError(source + ": OpenCASCADE failed while reading the " + kind + " file (" +
                     e.DynamicType()->Name() + ": " + e.GetMessageString() + ")");
  }
}

}  // namespace

RawGeometry read_step(const fs::path& path, const ReadOptions& options) {
  return read_cad<STEPControl_Reader>(path, options, "STEP");
}

RawGeometry read_iges(const fs::path& path, const ReadOptions& options) {
  return read_cad<IGESControl_Reader>(path, options, "IGES");
}

}  // namespace fingerforge
