// The part pipeline (SPEC §1): read → mm → up/rotate → validate/repair → COM → frame O.
#include "fingerforge/part/part.hpp"

#include <cmath>
#include <sstream>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/text.hpp"

namespace fingerforge {

namespace fs = std::filesystem;

namespace {

std::string fmt_mm(double v) {
  std::ostringstream ss;
  ss.precision(v < 10 ? 3 : 4);
  ss << v;
  return ss.str();
}

// Plausible parts are 1 mm to 5 m across (issue 2 item 6). Outside that, name the unit
// that would bring the size closest to 100 mm.
void check_plausible_size(const Part& part, const std::string& src, bool units_from_file, Warnings& warnings) {
  const double across = part.bbox_O.extents().maxCoeff();
  if (across >= 1.0 && across <= 5000.0) return;
  const double in_file_units = across / part.mm_per_file_unit;
  LengthUnit best = part.units;
  double best_score = 1e300;
  for (LengthUnit u : {LengthUnit::mm, LengthUnit::cm, LengthUnit::m, LengthUnit::in}) {
    if (u == part.units) continue;
    const double size = in_file_units * mm_per_unit(u);
    if (size < 1.0 || size > 5000.0) continue;
    const double score = std::abs(std::log10(size / 100.0));
    if (score < best_score) {
      best_score = score;
      best = u;
    }
  }
  std::string msg = src + ": the part is " + fmt_mm(across) + " mm across read in " + unit_name(part.units) +
                    (across < 1.0 ? ", implausibly small" : ", implausibly large");
  if (best != part.units) {
    msg += "; it is likely in " + std::string(unit_name(best)) + " (" +
           fmt_mm(in_file_units * mm_per_unit(best)) + " mm across)";
    msg += units_from_file ? ": the file's declared unit may be wrong" : ": give units " + std::string(unit_name(best));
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

Part make_part(RawGeometry raw, const fs::path& source, FileFormat format, const LoadOptions& options) {
  const std::string src = source.string();
  Part part;
  part.source = source;
  part.format = format;
  part.is_point_cloud = raw.is_point_cloud;
  part.bodies = raw.bodies;
  part.warnings = std::move(raw.warnings);

  // Units: CAD files and 3MF carry their own; the mesh formats take the caller's.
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
  const double s = part.mm_per_file_unit;
  part.R_OF = rotation_from_degrees(options.rotate_deg) * up_rotation(options.up);
  const Mat3& R = part.R_OF;

  // Coordinates up to kMaxCoordinateMm in mm keep every product of validation and the mass
  // properties (up to a length to the fifth) finite; beyond it a conversion to mm or those
  // products overflow (fuzzing found 1e308 read in m). No part is that large or that far
  // from its file's origin, so the file or its units are wrong.
  auto check_range = [&](const Vec3& p_file, const std::string& what) {
    const double c = p_file.cwiseAbs().maxCoeff();
    if (c * s <= kMaxCoordinateMm) return;
    std::ostringstream ss;
    ss << src << ": " << what << " has the coordinate " << c << " (file units), which read in " << unit_name(part.units)
       << " is ";
    if (std::isfinite(c * s)) {
      ss << c * s << " mm";
    } else {
      ss << "more mm than a double holds";
    }
    ss << "; coordinates are limited to ±" << kMaxCoordinateMm
       << " mm (no part is that large or that far from the file's origin): check the file and its units";
    throw InputError(ss.str());
  };
  if (options.com_file) {
    if (!options.com_file->allFinite()) throw InputError(src + ": the given com has a coordinate that is not finite");
    check_range(*options.com_file, "the given com");
  }

  auto check_finite = [&](const std::vector<Vec3>& pts, const char* what) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (!pts[i].allFinite()) {
        throw InputError(src + ": " + what + " " + std::to_string(i) + " has a coordinate that is not finite");
      }
      check_range(pts[i], what + (" " + std::to_string(i)));
    }
  };

  Vec3 com_rot = Vec3::Zero();  // COM in the rotated (O-aligned) axes, before translation
  if (raw.is_point_cloud) {
    if (raw.cloud.points.empty()) throw InputError(src + ": the point cloud has no points");
    check_finite(raw.cloud.points, "point");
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
  } else {
    if (raw.mesh.triangles.empty()) throw InputError(src + ": the file has no triangles");
    check_finite(raw.mesh.vertices, "vertex");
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
  }
  part.com_file_mm = R.transpose() * com_rot;
  part.z_top = part.bbox_O.max.z();
  check_plausible_size(part, src, raw.units_in_mm, part.warnings);
  return part;
}

Part load_part(const fs::path& path, const LoadOptions& options) {
  const FileFormat format = format_from_extension(path);
  RawGeometry raw = read_geometry(path, options.read);
  return make_part(std::move(raw), path, format, options);
}

}  // namespace fingerforge
