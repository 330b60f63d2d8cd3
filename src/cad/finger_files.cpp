// The finger files (issue 6 item 3): STEP, STL and 3MF of each finger, the preview and
// a manifest with the design, the settings and what the exported meshes measure.
#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <Standard_Failure.hxx>
#include <Standard_Version.hxx>
#include <TopExp_Explorer.hxx>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>

#include "cad/finger_preview.hpp"
#include "cad/finger_shape.hpp"
#include "cad/manifest.hpp"
#include "cad/solid_measure.hpp"
#include "cad/step_export.hpp"
#include "fingerforge/cad/finger.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/part/cad_import.hpp"
#include "fingerforge/part/mass_properties.hpp"

namespace fingerforge {

namespace fs = std::filesystem;

namespace {

FingerSolidInfo measure(const TopoDS_Shape& shape) { return cad_detail::measure_solid(shape); }

void check_finger(int finger) {
  if (finger != 1 && finger != 2) {
    throw InputError("finger " + std::to_string(finger) + ": expected finger 1 (one tip) or 2 (two tips)");
  }
}

TopoDS_Shape build(const FingerDesign& design, int finger) {
  check_finger(finger);
  design.validate("finger");
  return detail::make_finger_shape(design, finger);
}

// The double nearest the decimal, so the manifest prints "33.0", not "32.99999999999999".
double rounded(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  const double r = std::strtod(buf, nullptr);
  return r == 0.0 ? 0.0 : r;
}

void prepare_out_dir(const fs::path& dir) {
  std::error_code ec;
  const auto st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st)) {
    throw InputError(dir.string() + ": exists and is not a folder; give a folder for the finger files");
  }
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
}

nlohmann::ordered_json settings_json(const FingerDesign& d) {
  using json = nlohmann::ordered_json;
  const FingerShape& g = d.shape;
  json j;
  j["d_f_mm"] = d.shape.d_f;
  j["tip_depth_mm"] = d.shape.tip_depth;
  j["grasp_depth_mm"] = d.grasp_depth ? json(*d.grasp_depth) : json(nullptr);
  j["tip_radius_mm"] = g.tip_radius;
  j["tip_height_mm"] = g.tip_height;
  j["base_length_mm"] = g.base_length;
  j["base_width_mm"] = g.base_width;
  j["base_height_mm"] = g.base_height;
  j["mount"] = mount_name(g.mount);
  if (g.mount == FingerMount::flat) {
    const FlatMount& f = g.flat;
    j["flat"] = {{"plate_thickness_mm", f.plate_thickness},
                 {"plate_depth_mm", f.plate_depth},
                 {"bolts_lateral", f.bolts_lateral},
                 {"bolts_depth", f.bolts_depth},
                 {"bolt_pitch_lateral_mm", f.bolt_pitch_lateral},
                 {"bolt_pitch_depth_mm", f.bolt_pitch_depth},
                 {"bolt_hole_diameter_mm", f.bolt_hole_diameter},
                 {"counterbore_diameter_mm", f.counterbore_diameter},
                 {"counterbore_depth_mm", f.counterbore_depth}};
  }
  j["datum_height_mm"] = rounded(g.datum_height(), 6);
  return j;
}

void write_manifest(const fs::path& path, const FingerDesign& design, const FingerFiles& files,
                    const ReadOptions& tess) {
  using json = nlohmann::ordered_json;
  json fingers = json::array();
  for (const FingerFile& f : files.fingers) {
    json m;
    m["tip_offsets_mm"] = json::array();
    for (double u : f.measured.tip_offsets_mm) m["tip_offsets_mm"].push_back(rounded(u, 6));
    m["tip_distance_mm"] = rounded(f.measured.tip_distance_mm, 6);
    m["tip_depth_mm"] = rounded(f.measured.tip_depth_mm, 6);
    m["contact_plane_z_mm"] = rounded(f.measured.contact_plane_z_mm, 6);
    m["tip_height_mm"] = rounded(f.measured.tip_height_mm, 6);
    json j;
    j["finger"] = f.finger;
    // The contacts the tips make (a 2 + 2 finger's finger 1 has two, CP1a and CP1b).
    j["tips"] = f.finger == 2 ? "CP2, CP3" : design.shape.finger_tips(1).size() == 2 ? "CP1a, CP1b" : "CP1";
    j["step"] = f.step.filename().string();
    j["stl"] = f.stl.filename().string();
    j["3mf"] = f.threemf.filename().string();
    j["volume_mm3"] = rounded(f.solid.volume_mm3, 3);
    j["mesh_volume_mm3"] = rounded(f.mesh_volume_mm3, 3);
    j["triangles"] = f.triangles;
    j["faces"] = f.solid.faces;
    j["bbox_mm"] = {{"min",
                     {rounded(f.solid.bbox_mm.min.x(), 6), rounded(f.solid.bbox_mm.min.y(), 6),
                      rounded(f.solid.bbox_mm.min.z(), 6)}},
                    {"max",
                     {rounded(f.solid.bbox_mm.max.x(), 6), rounded(f.solid.bbox_mm.max.y(), 6),
                      rounded(f.solid.bbox_mm.max.z(), 6)}}};
    j["measured_on_mesh"] = std::move(m);
    fingers.push_back(std::move(j));
  }
  json root;
  root["generator"] = std::string("fingerforge ") + kVersion + " finger (Open CASCADE " + OCC_VERSION_COMPLETE + ")";
  root["frame"] =
      "finger frame F, mm: x_F closing direction (towards the part), z_F up towards the hand, y_F = z_F x x_F; "
      "origin at the middle of the tip row on the contact plane; finger 1: x_F = x_g, y_F = y_g; finger 2: "
      "x_F = -x_g, y_F = -y_g";
  root["design"] = settings_json(design);
  root["tessellation"] = cad_detail::tessellation_json(tess);
  root["preview"] = files.preview.empty() ? json(nullptr) : json(files.preview.filename().string());
  root["fingers"] = std::move(fingers);
  cad_detail::write_manifest(path, root);
}

}  // namespace

FingerSolidInfo finger_solid_info(const FingerDesign& design, int finger) {
  const TopoDS_Shape shape = build(design, finger);
  try {
    return measure(shape);
  } catch (const Standard_Failure& e) {
    throw InputError("finger " + std::to_string(finger) + ": OpenCASCADE failed measuring the solid (" +
                     e.GetMessageString() + ")");
  }
}

FingerFiles write_fingers(const FingerDesign& design, const fs::path& out_dir, const FingerWriteOptions& options) {
  design.validate("finger");
  const ReadOptions& tess = options.tessellation;
  validate_tessellation(tess);
  prepare_out_dir(out_dir);

  FingerFiles files;
  files.dir = out_dir;
  std::array<TriangleMesh, kFingerCount> meshes;
  for (int k = 0; k < kFingerCount; ++k) {
    const int n = k + 1;
    const std::string name = "finger" + std::to_string(n);
    FingerFile& f = files.fingers[static_cast<std::size_t>(k)];
    f.finger = n;
    f.step = out_dir / (name + ".step");
    f.stl = out_dir / (name + ".stl");
    f.threemf = out_dir / (name + ".3mf");
    const TopoDS_Shape shape = build(design, n);
    try {
      f.solid = measure(shape);
    } catch (const Standard_Failure& e) {
      throw InputError(name + ": OpenCASCADE failed measuring the solid (" + std::string(e.GetMessageString()) + ")");
    }
    FF_ASSERT(f.solid.valid && f.solid.solids == 1, "a validated finger design is not one valid solid");
    char desc[160];
    std::snprintf(desc, sizeof desc, "fingerforge %s (%s) for d_f = %g mm, h_t = %g mm (mm, frame F)", name.c_str(),
                  n == 1 ? "one tip" : "two tips", design.shape.d_f, design.shape.tip_depth);
    detail::write_step_reproducible(shape, f.step, {name, desc});
    // The STL and 3MF are what the loader makes of the STEP just written: all three agree.
    RawGeometry raw = read_step(f.step, tess);
    write_stl_binary(raw.mesh, f.stl, std::string("fingerforge ") + name + " (mm, frame F)");
    write_3mf(raw.mesh, f.threemf, name);
    f.triangles = raw.mesh.triangles.size();
    f.mesh_volume_mm3 = mass_properties(raw.mesh).volume;
    f.measured = measure_finger_mesh(raw.mesh);
    meshes[static_cast<std::size_t>(k)] = std::move(raw.mesh);
  }
  if (options.preview) {
    files.preview = out_dir / kFingerPreviewName;
    detail::draw_finger_preview(design, meshes, files.preview);
  }
  files.manifest = out_dir / kFingerManifestName;
  write_manifest(files.manifest, design, files, tess);
  return files;
}

}  // namespace fingerforge
