// The demo part catalogue, its measurements and the files `fingerforge parts` writes.
#include "fingerforge/cad/demo_parts.hpp"

#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <Standard_Failure.hxx>
#include <Standard_Version.hxx>
#include <TopExp_Explorer.hxx>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "cad/demo_shapes.hpp"
#include "cad/manifest.hpp"
#include "cad/solid_measure.hpp"
#include "cad/step_export.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/part/cad_import.hpp"

namespace fingerforge {

namespace fs = std::filesystem;

namespace {

const std::vector<DemoPart>& catalogue() {
  static const std::vector<DemoPart> parts = [] {
    std::vector<DemoPart> p;
    p.push_back({"housing",
                 "Twin-bore compressor housing after the paper's object 1 (Table 2: 104 x 147 x 28 mm, 300 g): "
                 "two overlapping circular lobes with a bolt lug at each side of the waist, two overlapping blind "
                 "bores from the top and shaft holes through the floor. Exercises a long part whose side contour "
                 "is concave at the waist and at the filleted lug junctions.",
                 Vec3(104, 147, 28), kDemoDensityPla_g_per_cm3, kDemoFriction, 1, 300.0});
    p.push_back({"cover",
                 "Bearing cover after the paper's object 2 (Table 2: 104 x 103 x 31 mm, 200 g): round body with "
                 "three bolt lobes at 120 degrees (filleted where they meet the body), a low boss ring on top, a "
                 "shaft hole and a bearing recess from below. Exercises a lobed contour whose box is not centred "
                 "on the centre of mass.",
                 Vec3(104, 103, 31), kDemoDensityPla_g_per_cm3, kDemoFriction, 2, 200.0});
    p.push_back({"skew_plate",
                 "After the paper's object 3 (Table 2: 69 x 48 x 10 mm, 30 g): a plate whose outline is an "
                 "irregular convex pentagon with no two sides parallel (the closest pair is 16 degrees apart), "
                 "one hole. Exercises grasps without parallel opposing faces, and a small part that limits the "
                 "finger spacing d_f.",
                 Vec3(69, 48, 10), kDemoDensityPla_g_per_cm3, kDemoFriction, 3, 30.0});
    p.push_back({"clip",
                 "C-shaped clip, 80 x 50 x 18 mm: a 24 mm slot from the +x side opens into a 30 mm round pocket, "
                 "rounded outer corners. Exercises a concave side contour with an undercut: a tip line can cross "
                 "the part four times, and only the outermost hits are contacts.",
                 Vec3(80, 50, 18), kDemoDensityPla_g_per_cm3, kDemoFriction, std::nullopt, std::nullopt});
    p.push_back({"rosette",
                 "Five-lobed rosette (gear-like), 81 x 78 x 16 mm: convex lobe arcs joined tangentially by concave "
                 "valley arcs, centre hole. Exercises contact normals that turn smoothly through concave regions, "
                 "and a box that is not symmetric about the centre of mass in y.",
                 Vec3(81.06, 78.27, 16), kDemoDensityPla_g_per_cm3, kDemoFriction, std::nullopt, std::nullopt});
    return p;
  }();
  return parts;
}

std::string known_names() {
  std::string s;
  for (const auto& p : catalogue()) s += (s.empty() ? "" : ", ") + p.name;
  return s;
}

DemoSolidInfo measure(const TopoDS_Shape& shape) {
  DemoSolidInfo info;
  static_cast<SolidInfo&>(info) = cad_detail::measure_solid(shape);
  info.top_z_mm = info.bbox_mm.max.z();
  return info;
}

double mass_g(const DemoPart& part, double volume_mm3) { return volume_mm3 * 1e-3 * part.density_g_per_cm3; }

// Rounded to `decimals` places for the manifest: the double nearest the decimal, which
// the JSON writer prints in its shortest form ("241739.743", not "241739.74300000002").
double rounded(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  const double r = std::strtod(buf, nullptr);
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}
nlohmann::ordered_json vec(const Vec3& v, int decimals) {
  return nlohmann::ordered_json::array({rounded(v.x(), decimals), rounded(v.y(), decimals), rounded(v.z(), decimals)});
}

void prepare_out_dir(const fs::path& dir) {
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st)) {
    throw InputError(dir.string() + ": exists and is not a folder; give a folder for the demo parts");
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
}

void write_manifest(const fs::path& path, const std::vector<DemoPartFiles>& files, const ReadOptions& tess) {
  using json = nlohmann::ordered_json;
  json parts = json::array();
  for (const DemoPartFiles& f : files) {
    json p;
    p["name"] = f.part.name;
    p["description"] = f.part.description;
    p["step"] = f.step.filename().string();
    p["stl"] = f.stl.filename().string();
    p["units"] = "mm";
    p["volume_mm3"] = rounded(f.solid.volume_mm3, 3);
    p["density_g_per_cm3"] = f.part.density_g_per_cm3;
    p["mass_g"] = rounded(f.mass_g, 2);
    p["friction"] = f.part.friction;
    p["com_mm"] = vec(f.solid.com_mm, 6);
    p["bbox_mm"] = {{"min", vec(f.solid.bbox_mm.min, 6)},
                    {"max", vec(f.solid.bbox_mm.max, 6)},
                    {"size", vec(f.solid.bbox_mm.extents(), 6)}};
    p["top_z_mm"] = rounded(f.solid.top_z_mm, 6);
    p["faces"] = f.solid.faces;
    p["stl_triangles"] = f.stl_triangles;
    p["paper_object"] = f.part.paper_object ? json(*f.part.paper_object) : json(nullptr);
    p["paper_mass_g"] = f.part.paper_mass_g ? json(*f.part.paper_mass_g) : json(nullptr);
    parts.push_back(std::move(p));
  }
  json m;
  m["generator"] = std::string("fingerforge ") + kVersion + " parts (Open CASCADE " + OCC_VERSION_COMPLETE + ")";
  m["material"] = {{"name", "PLA, 3D printed (as the paper's test parts)"},
                   {"density_g_per_cm3", kDemoDensityPla_g_per_cm3}};
  m["tessellation"] = cad_detail::tessellation_json(tess);
  m["frame"] = "file frame, +z up, top face flat; origin at a datum of the part, not the centre of mass";
  m["parts"] = std::move(parts);

  cad_detail::write_manifest(path, m);
}

}  // namespace

std::vector<std::string> demo_part_names() {
  std::vector<std::string> names;
  for (const auto& p : catalogue()) names.push_back(p.name);
  return names;
}

std::vector<DemoPart> demo_parts() { return catalogue(); }

const DemoPart& demo_part(const std::string& name) {
  for (const auto& p : catalogue()) {
    if (p.name == name) return p;
  }
  throw InputError("demo part '" + name + "': unknown; the demo parts are " + known_names());
}

DemoSolidInfo demo_solid_info(const std::string& name) {
  const DemoPart& part = demo_part(name);
  try {
    return measure(detail::make_demo_shape(part.name));
  } catch (const Standard_Failure& e) {
    throw InputError("demo part '" + name + "': OpenCASCADE failed (" + e.GetMessageString() + ")");
  }
}

std::vector<DemoPartFiles> write_demo_parts(const fs::path& out_dir, const DemoPartOptions& options) {
  std::vector<const DemoPart*> selected;
  if (options.names.empty()) {
    for (const auto& p : catalogue()) selected.push_back(&p);
  } else {
    for (const auto& n : options.names) selected.push_back(&demo_part(n));
  }
  const ReadOptions& tess = options.tessellation;
  validate_tessellation(tess);
  prepare_out_dir(out_dir);

  std::vector<DemoPartFiles> files;
  for (const DemoPart* part : selected) {
    DemoPartFiles f;
    f.part = *part;
    f.step = out_dir / (part->name + ".step");
    f.stl = out_dir / (part->name + ".stl");
    try {
      const TopoDS_Shape shape = detail::make_demo_shape(part->name);
      f.solid = measure(shape);
      FF_ASSERT(f.solid.valid && f.solid.solids == 1, "demo part is not one valid solid");
      detail::write_step_reproducible(shape, f.step,
                                      {part->name, "fingerforge demo part " + part->name + " (mm, +z up)"});
    } catch (const Standard_Failure& e) {
      throw InputError(f.step.string() + ": OpenCASCADE failed building the demo part (" + e.GetMessageString() +
                       ")");
    }
    // The STL is what the loader makes of the STEP just written: the two agree exactly.
    const RawGeometry raw = read_step(f.step, tess);
    write_stl_binary(raw.mesh, f.stl, "fingerforge demo part " + part->name + " (mm)");
    f.stl_triangles = raw.mesh.triangles.size();
    f.mass_g = mass_g(*part, f.solid.volume_mm3);
    files.push_back(std::move(f));
  }
  write_manifest(out_dir / kDemoManifestName, files, tess);
  return files;
}

}  // namespace fingerforge
