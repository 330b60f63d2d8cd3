#pragma once
// The project's own demo parts (issue 2 item 4): parametric OpenCASCADE solids in the
// spirit of the paper's Table 2 (Hota et al. 2024, §6, Figure 14), written as STEP and
// binary STL with a small JSON manifest. No third-party model is needed to run the demo.
//
// Every part has +z up, a flat top face, and a file origin that is a datum of the part
// (a bore axis, a corner), never its centre of mass, so that framing is exercised.
// Lengths mm, volume mm³, mass g, density g/cm³. See docs/demo-parts.md.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fingerforge/cad/solid.hpp"
#include "fingerforge/core/types.hpp"
#include "fingerforge/part/mesh.hpp"
#include "fingerforge/part/readers.hpp"

namespace fingerforge {

// All demo parts are priced as 3D-printed PLA, as the paper's parts were (Figure 15).
inline constexpr double kDemoDensityPla_g_per_cm3 = 1.24;
inline constexpr double kDemoFriction = 0.6;  // Table 2

// What a demo part is, independent of its geometry.
struct DemoPart {
  std::string name;                 // file stem and part name, e.g. "housing"
  std::string description;          // what it is and what it exercises
  Vec3 nominal_size_mm = Vec3::Zero();  // intended box extents x × y × z
  double density_g_per_cm3 = kDemoDensityPla_g_per_cm3;
  double friction = kDemoFriction;
  std::optional<int> paper_object;  // the Table 2 object it stands in for, if any
  std::optional<double> paper_mass_g;  // Table 2's weight of that object
};

// The names, in manifest order: housing, cover, skew_plate, clip, rosette.
[[nodiscard]] std::vector<std::string> demo_part_names();
[[nodiscard]] std::vector<DemoPart> demo_parts();
// InputError naming the known parts for an unknown name.
[[nodiscard]] const DemoPart& demo_part(const std::string& name);

// Properties of the exact solid (B-rep), in the file frame.
struct DemoSolidInfo : SolidInfo {  // com_mm in the file frame
  double top_z_mm = 0.0;              // height of the flat top face
};
// Builds the solid and measures it. InputError for an unknown name.
[[nodiscard]] DemoSolidInfo demo_solid_info(const std::string& name);

struct DemoPartOptions {
  std::vector<std::string> names;   // empty: every demo part
  ReadOptions tessellation;         // the STL is this tessellation of the written STEP
};

// What write_demo_parts wrote for one part.
struct DemoPartFiles {
  DemoPart part;
  DemoSolidInfo solid;
  std::filesystem::path step;       // <out_dir>/<name>.step (AP214, mm)
  std::filesystem::path stl;        // <out_dir>/<name>.stl (binary)
  std::size_t stl_triangles = 0;
  double mass_g = 0.0;              // solid.volume_mm3 × density
};

// Writes <name>.step, <name>.stl for each part and manifest.json into out_dir (created
// if missing). The STL is the mesh that read_step gives for the written STEP at the
// given deflections, so STEP and STL agree exactly as the loader sees them. The same
// options give byte-identical files (fixed STEP header, serial meshing). InputError
// naming the path when out_dir cannot be created or a file cannot be written, and for
// an unknown part name or bad tessellation settings.
std::vector<DemoPartFiles> write_demo_parts(const std::filesystem::path& out_dir, const DemoPartOptions& options);

// The file name of the manifest inside out_dir.
inline constexpr const char* kDemoManifestName = "manifest.json";

// Demo part `name`'s faces written as IGES trimmed surfaces only (entity 144, no solid, mm), the
// form most real IGES files take: input for the importer's sewing path. With drop_top_face the
// flat top face is left out, so the surfaces cannot close. InputError for an unknown name or
// when the file cannot be written.
void write_demo_part_iges_surfaces(const std::string& name, const std::filesystem::path& path,
                                   bool drop_top_face = false);

}  // namespace fingerforge
