// The part pipeline (SPEC §1): read → mm → up/rotate → validate/repair → COM → frame O.
#include "fingerforge/part/part.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/text.hpp"

namespace fingerforge {

namespace fs = std::filesystem;

namespace {

std::string fmt_mm(double v) {
  char b[64];
  if (v >= 1e4 && v < 1e15) {
    std::snprintf(b, sizeof b, "%.0f", v);  // 120000, not 1.2e+05
  } else {
    std::snprintf(b, sizeof b, v < 10 ? "%.3g" : "%.4g", v);
  }
  return b;
}

const char* unit_words(LengthUnit u) {
  switch (u) {
    case LengthUnit::mm: return "millimetres";
    case LengthUnit::cm: return "centimetres";
    case LengthUnit::m: return "metres";
    case LengthUnit::in: return "inches";
  }
  return "?";
}

bool plausible(double across_mm) { return across_mm >= kMinPlausibleMm && across_mm <= kMaxPlausibleMm; }

// Another reading of the file: the unit it would be in (a file without units of its own)
// or the scale that would undo a wrong declared unit, and the factor it puts on every size.
struct Reading {
  LengthUnit unit = LengthUnit::mm;
  double factor = 1.0;
};

// The readings other than the current one. A file with its own units was converted to mm,
// so its readings are the factors between the units (a metre file labelled mm: 1000).
std::vector<Reading> other_readings(const Part& part) {
  std::vector<Reading> r;
  for (LengthUnit u : {LengthUnit::mm, LengthUnit::cm, LengthUnit::m, LengthUnit::in}) {
    if (u == part.units) continue;
    r.push_back({u, mm_per_unit(u) / part.mm_per_file_unit});
    if (part.units_from_file && u != LengthUnit::in) r.push_back({u, 1.0 / mm_per_unit(u)});  // not 1/25.4
  }
  return r;
}

// The reading that brings the part closest to 100 mm across, among those that make it
// plausibly sized and for which `ok(factor)` holds.
template <class Ok>
std::optional<Reading> likely_reading(const Part& part, Ok&& ok) {
  const double across = part.bbox_O.extents().maxCoeff();
  std::optional<Reading> best;
  double best_score = 1e300;
  for (const Reading& r : other_readings(part)) {
    const double size = across * r.factor;
    if (!plausible(size) || !ok(r.factor)) continue;
    const double score = std::abs(std::log10(size / 100.0));
    if (score < best_score) {
      best_score = score;
      best = r;
    }
  }
  return best;
}

std::string factor_text(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", f);
  return b;
}

// What to do for the reading r, then what the part would be: "if the file is in metres,
// set units: m (it would be 60 mm)".
std::string reading_advice(const Part& part, const Reading& r, const std::string& would_be) {
  if (part.units_from_file) {
    return "if the file's declared unit is wrong, set scale: " + factor_text(r.factor * part.scale) + " (" + would_be +
           ")";
  }
  return "if the file is in " + std::string(unit_words(r.unit)) + ", set units: " + unit_name(r.unit) + " (" +
         would_be + ")";
}

// Plausible parts are kMinPlausibleMm to kMaxPlausibleMm across (issue 2 item 6, issue 13).
// Outside that, name the reading that would bring the size closest to 100 mm.
void check_plausible_size(const Part& part, const std::string& src, Warnings& warnings) {
  const double across = part.bbox_O.extents().maxCoeff();
  if (plausible(across)) return;
  std::string msg = src + ": the part is " + fmt_mm(across) + " mm across";
  if (part.units_from_file) msg += " in the units the file declares";
  if (part.scale != 1.0) msg += " (scale " + factor_text(part.scale) + ")";
  const auto r = likely_reading(part, [](double) { return true; });
  if (r) {
    msg += "; " + reading_advice(part, *r, "it would be " + fmt_mm(across * r->factor) + " mm");
  } else {
    msg += std::string(across < kMinPlausibleMm ? ", implausibly small" : ", implausibly large") +
           " in any unit (parts are " + fmt_mm(kMinPlausibleMm) + " mm to " + fmt_mm(kMaxPlausibleMm / 1000) +
           " m across): check the file, its units and its scale";
  }
  warnings.push_back({"units", msg});
}

std::string open_mesh_message(const std::string& src, const ValidationReport& v) {
  std::ostringstream ss;
  ss << src << ": the mesh is not closed and consistently oriented (" << plural(v.boundary_edges, "open boundary edge")
     << ", " << plural(v.nonmanifold_edges, "non-manifold edge") << ", "
     << plural(v.inconsistent_edges, "inconsistently wound edge") << "; " << plural(v.unbalanced_edges, "edge")
     << " in all not matched by an opposite edge), so its volume and centre of mass "
     << "cannot be trusted; repair the file (close the holes, make the winding consistent) or give the part's "
     << "com (in the file's frame and units)";
  return ss.str();
}

}  // namespace

namespace {

// Units (CAD files and 3MF carry their own; the mesh formats take the caller's) and scale.
void set_units(Part& part, const RawGeometry& raw, FileFormat format, const LoadOptions& options,
               const std::string& src) {
  part.units_from_file = raw.units_in_mm;
  if (raw.units_in_mm) {
    part.units = LengthUnit::mm;
    part.mm_per_file_unit = 1.0;
    if (options.units_given && options.units != LengthUnit::mm) {
      part.warnings.push_back({"units_ignored", src + ": " + format_name(format) +
                                                    " files carry their own units; the given units " +
                                                    unit_name(options.units) + " were ignored"});
    }
  } else {
    part.units = options.units;
    part.mm_per_file_unit = mm_per_unit(options.units);
  }
  if (!std::isfinite(options.scale) || !(options.scale > 0)) {
    std::ostringstream ss;
    ss << src << ": scale: expected a finite factor > 0, found " << options.scale;
    throw InputError(ss.str());
  }
  part.scale = options.scale;
}

// Coordinates up to kMaxCoordinateMm in mm keep every product of validation and the mass
// properties (up to a length to the fifth) finite; beyond it a conversion to mm or those
// products overflow (fuzzing found 1e308 read in m). No part is that large or that far from
// its file's origin, so the file or its units are wrong.
struct CoordinateCheck {
  const std::string& src;
  const Part& part;
  double s;  // mm per file unit, scale included
  void operator()(const Vec3& p_file, const std::string& what) const {
    const double c = p_file.cwiseAbs().maxCoeff();
    if (c * s <= kMaxCoordinateMm) return;
    std::ostringstream ss;
    ss << src << ": " << what << " has the coordinate " << c << " (file units), which read in " << unit_name(part.units)
       << (part.scale != 1.0 ? " and scaled by " + factor_text(part.scale) : std::string()) << " is ";
    if (std::isfinite(c * s)) {
      ss << c * s << " mm";
    } else {
      ss << "more mm than a double holds";
    }
    ss << "; coordinates are limited to ±" << kMaxCoordinateMm
       << " mm (no part is that large or that far from the file's origin): check the file and its units";
    throw InputError(ss.str());
  }
  // Every point finite and in range ("<what> <i> has a coordinate that is not finite").
  void all(const std::vector<Vec3>& pts, const char* what) const {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!pts[i].allFinite()) {
        throw InputError(src + ": " + what + " " + std::to_string(i) + " has a coordinate that is not finite");
      }
      (*this)(pts[i], what + (" " + std::to_string(i)));
    }
  }
};

// A point cloud in frame O: its given COM at the origin (a cloud has no volume). Returns
// the COM in the rotated axes.
Vec3 place_cloud(Part& part, const RawGeometry& raw, const LoadOptions& options, const std::string& src,
                 const CoordinateCheck& check_range, double s, const Mat3& R) {
  Vec3 com_rot = Vec3::Zero();
  if (raw.cloud.points.empty()) throw InputError(src + ": the point cloud has no points");
  check_range.all(raw.cloud.points, "point");
  if (!options.com_file) {
    throw InputError(src + ": a point cloud has no volume, so its centre of mass cannot be computed; give the "
                           "part's com (in the file's frame and units)");
  }
  part.cloud_O.points.reserve(raw.cloud.points.size());
  for (const Vec3& p : raw.cloud.points) part.cloud_O.points.push_back(R * (s * p));
  for (const Vec3& n : raw.cloud.normals) {
    // A normal so long or so short that R·n or its squared length would overflow or
    // underflow is scaled to a largest component of 1 first (the fuzz target's result check:
    // 1.7e308 gave a NaN normal, 1e-160 one that was not of unit length).
    const double m = n.cwiseAbs().maxCoeff();
    const Vec3 rn = m > 0 && (m < 1e-100 || m > 1e100) ? Vec3(R * (n / m)) : Vec3(R * n);
    const double len = rn.norm();
    part.cloud_O.normals.push_back(len > 0 ? Vec3(rn / len) : Vec3::Zero());
  }
  part.com_given = true;
  com_rot = R * (s * *options.com_file);
  for (Vec3& p : part.cloud_O.points) p -= com_rot;
  part.bbox_O = bounding_box(part.cloud_O.points);
  return com_rot;
}

// A mesh cleaned and placed in frame O, its COM (computed, or the given one) at the origin,
// with its mass properties. Returns the COM in the rotated axes.
Vec3 place_mesh(Part& part, RawGeometry& raw, const LoadOptions& options, const std::string& src,
                const CoordinateCheck& check_range, double s, const Mat3& R) {
  Vec3 com_rot = Vec3::Zero();
  if (raw.mesh.triangles.empty()) throw InputError(src + ": the file has no triangles");
  check_range.all(raw.mesh.vertices, "vertex");
  TriangleMesh& mesh = raw.mesh;
  for (Vec3& p : mesh.vertices) p = R * (s * p);
  part.validation = clean_mesh(mesh, options.clean, part.warnings);
  const ValidationReport& v = part.validation;
  if (mesh.triangles.empty()) {
    throw InputError(src + ": no usable triangles: " +
                     (v.input_triangles == 1 ? std::string("its 1 face is degenerate (zero area)")
                                             : "all " + plural(v.input_triangles, "face") +
                                                   " are degenerate (zero area) or duplicates"));
  }
  MassProperties mp = mass_properties(mesh);
  if (options.com_file) {
    part.com_given = true;
    com_rot = R * (s * *options.com_file);
    if (!v.volume_trustworthy()) {
      part.warnings.push_back({"open_mesh", open_mesh_message(src, v) + " — the given com is used; the volume "
                                                                        "and inertia reported are not reliable"});
    }
    // Inertia about the given COM (parallel axis from the volume's own centre).
    const Vec3 d = com_rot - mp.com;
    mp.inertia_per_density += mp.volume * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  } else {
    if (!v.volume_trustworthy()) {
      // What the importer said about how the surface was made (e.g. sewn from surfaces)
      // explains the refusal, so it goes with it.
      std::string msg = open_mesh_message(src, v);
      for (const Warning& w : part.warnings) {
        if (w.code == "sewn") msg += "; " + w.message;
      }
      throw InputError(msg);
    }
    if (!(mp.volume > 0)) {
      throw InputError(src + ": the closed mesh encloses no volume (" + std::to_string(mp.volume) + " mm³)");
    }
    com_rot = mp.com;
  }
  for (Vec3& p : mesh.vertices) p -= com_rot;
  mp.com = Vec3::Zero();
  part.mass = mp;
  part.mesh_O = std::move(mesh);
  part.bbox_O = bounding_box(part.mesh_O.vertices);
  return com_rot;
}

}  // namespace

Part make_part(RawGeometry raw, const fs::path& source, FileFormat format, const LoadOptions& options) {
  const std::string src = source.string();
  Part part;
  part.source = source;
  part.format = format;
  part.is_point_cloud = raw.is_point_cloud;
  part.bodies = raw.bodies;
  part.warnings = std::move(raw.warnings);
  set_units(part, raw, format, options, src);
  const double s = part.mm_per_file_unit * options.scale;
  part.R_OF = rotation_from_degrees(options.rotate_deg) * up_rotation(options.up);
  const Mat3& R = part.R_OF;
  const CoordinateCheck check_range{src, part, s};
  if (options.com_file) {
    if (!options.com_file->allFinite()) throw InputError(src + ": the given com has a coordinate that is not finite");
    check_range(*options.com_file, "the given com");
  }
  const Vec3 com_rot = raw.is_point_cloud ? place_cloud(part, raw, options, src, check_range, s, R)
                                          : place_mesh(part, raw, options, src, check_range, s, R);
  part.com_file_mm = R.transpose() * com_rot;
  part.z_top = part.bbox_O.max.z();
  check_plausible_size(part, src, part.warnings);
  return part;
}

std::string likely_unit_hint(const Part& part, double needed_height_mm) {
  const double height = part.bbox_O.extents().z();
  if (!(height > 0) || !std::isfinite(needed_height_mm)) return "";
  const auto r = likely_reading(part, [&](double f) { return height * f > needed_height_mm; });
  if (!r) return "";
  return reading_advice(part, *r, "the part would be " + fmt_mm(height * r->factor) + " mm tall");
}

Part load_part(const fs::path& path, const LoadOptions& options) {
  const FileFormat format = format_from_extension(path);
  RawGeometry raw = read_geometry(path, options.read);
  return make_part(std::move(raw), path, format, options);
}

}  // namespace fingerforge
