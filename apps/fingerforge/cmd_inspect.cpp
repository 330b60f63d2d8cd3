// fingerforge inspect FILE: the part model of one file (issue 2 item 10).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/part/part.hpp"
#include "part_json.hpp"

namespace fingerforge::cli {

namespace {

struct InspectArgs {
  std::string file;
  std::string units;
  double scale = 1.0;
  std::string up = "+z";
  std::vector<double> rotate_deg;
  std::vector<double> com;
  double density = 0.0;
  double deflection = 0.05;
  double angular_deflection = 0.1;
  bool json = false;
};

// The densest element, osmium, is 22.6 g/cm³: a density above this is a unit slip (kg/m³).
constexpr double kMaxDensityGPerCm3 = 100;

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

Vec3 vec3_arg(const std::vector<double>& v, const char* flag) {
  if (v.size() != 3) throw InputError(std::string(flag) + ": expected three comma-separated numbers");
  return {v[0], v[1], v[2]};
}

void print_text(const Part& p, double density) {
  const auto& v = p.validation;
  std::printf("file        %s (%s%s)\n", p.source.string().c_str(), format_name(p.format),
              p.bodies > 1 ? (", " + std::to_string(p.bodies) + " bodies").c_str() : "");
  if (p.scale != 1.0) {
    std::printf("units       %s, scaled by %s\n", unit_name(p.units), g(p.scale).c_str());
  } else {
    std::printf("units       %s\n", unit_name(p.units));
  }
  if (p.is_point_cloud) {
    std::printf("points      %zu (oriented point cloud)\n", p.cloud_O.points.size());
  } else {
    std::printf("triangles   %zu (read %zu; merged %zu coincident vertices; dropped %zu degenerate, %zu duplicate)\n",
                p.mesh_O.triangles.size(), v.input_triangles, v.merged_vertices, v.degenerate_faces,
                v.duplicate_faces);
    std::printf("edges       %zu open, %zu non-manifold, %zu inconsistently wound; %zu shell%s%s\n", v.boundary_edges,
                v.nonmanifold_edges, v.inconsistent_edges, v.shells, v.shells == 1 ? "" : "s",
                v.inverted_fixed ? "; inverted faces fixed" : "");
    std::printf("volume      %.6g mm³\n", p.mass.volume);
  }
  std::printf("com         (%.6g, %.6g, %.6g) mm in the file's axes%s\n", p.com_file_mm.x(), p.com_file_mm.y(),
              p.com_file_mm.z(), p.com_given ? " (given)" : "");
  std::printf("z_top       %.6g mm\n", p.z_top);
  const Vec3 e = p.bbox_O.extents();
  std::printf("bbox (O)    [%.6g, %.6g, %.6g] to [%.6g, %.6g, %.6g] mm; extents %.6g × %.6g × %.6g mm\n",
              p.bbox_O.min.x(), p.bbox_O.min.y(), p.bbox_O.min.z(), p.bbox_O.max.x(), p.bbox_O.max.y(),
              p.bbox_O.max.z(), e.x(), e.y(), e.z());
  if (!p.is_point_cloud) {
    const Mat3 I = p.mass.inertia_per_density * (density > 0 ? density / 1000.0 : 1.0);
    std::printf("inertia     diag (%.6g, %.6g, %.6g), off (%.6g, %.6g, %.6g) %s about the COM, axes of O\n", I(0, 0),
                I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2), density > 0 ? "g·mm²" : "mm⁵ per unit density");
    if (density > 0) std::printf("mass        %.6g g at %.6g g/cm³\n", p.mass.volume * density / 1000.0, density);
  }
  for (const Warning& w : p.warnings) std::printf("warning     %s\n", w.message.c_str());
}

}  // namespace

void add_inspect_command(CLI::App& app) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand("inspect", "Load one part file and print its part model: units, validation, "
                                                "volume, centre of mass, z_top and box in the object frame");
  cmd->add_option("file", args->file, "STL, OBJ, PLY, OFF, 3MF, STEP or IGES file")->required();
  cmd->add_option("--units", args->units, "units of a mesh file without its own: mm (default), cm, m, in");
  cmd->add_option("--scale", args->scale, "a plain factor after the units, before --up (normalised meshes; default 1)");
  cmd->add_option("--up", args->up, "the file axis that becomes +z: +x, -x, +y, -y, +z (default), -z");
  cmd->add_option("--rotate-deg", args->rotate_deg, "RX,RY,RZ: rotation in degrees after --up (extrinsic X, Y, Z)")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--com", args->com, "X,Y,Z: centre of mass in the file's frame and units (overrides the computed)")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--density", args->density, "g/cm³: also print mass and inertia in g·mm²");
  cmd->add_option("--deflection", args->deflection, "STEP/IGES chordal deflection in mm (default 0.05)");
  cmd->add_option("--angular-deflection", args->angular_deflection, "STEP/IGES angular deflection in rad (default 0.1)");
  cmd->add_flag("--json", args->json, "print JSON instead of text");
  cmd->callback([args] {
    LoadOptions opt;
    if (!args->units.empty()) {
      opt.units = parse_unit(args->units, "--units");
      opt.units_given = true;
    }
    opt.up = parse_up_axis(args->up, "--up");
    if (!args->rotate_deg.empty()) opt.rotate_deg = vec3_arg(args->rotate_deg, "--rotate-deg");
    if (!args->com.empty()) opt.com_file = vec3_arg(args->com, "--com");
    if (!(args->deflection > 0)) throw InputError("--deflection: expected a positive length in mm");
    if (!(args->angular_deflection > 0)) throw InputError("--angular-deflection: expected a positive angle in rad");
    if (!std::isfinite(args->scale) || !(args->scale > 0)) {
      throw InputError("--scale: expected a finite factor > 0, found " + g(args->scale));
    }
    opt.scale = args->scale;
    if (args->density < 0) throw InputError("--density: expected a positive density in g/cm³");
    if (!(args->density <= kMaxDensityGPerCm3)) {
      throw InputError("--density: expected at most " + g(kMaxDensityGPerCm3) +
                       " g/cm³ (osmium, the densest element, is 22.6), found " + g(args->density) +
                       " g/cm³; a density in kg/m³ is 1000 times its value in g/cm³");
    }
    opt.read.chordal_deflection_mm = args->deflection;
    opt.read.angular_deflection_rad = args->angular_deflection;
    const Part part = load_part(args->file, opt);
    if (args->json) {
      std::cout << part_to_json(part, args->density).dump(2) << "\n";
    } else {
      print_text(part, args->density);
    }
  });
}

}  // namespace fingerforge::cli
