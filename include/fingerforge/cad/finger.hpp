#pragma once
// Printable fingers (issue 6): the paper's parametric three-contact finger pair (Hota et
// al. 2024, Fig. 4 and Fig. 21) as OpenCASCADE solids, written as STEP (for CAD tools),
// binary STL and 3MF (for slicers) and drawn into a PNG preview with Cairo. See
// docs/fingers.md for the shape, the mounts and every setting.
//
// Finger frame F (each finger in its own file, mm): x_F is the closing direction (from
// the finger towards the part), z_F points up towards the hand (the object frame's +z,
// SPEC §1), y_F = z_F × x_F is lateral. The origin is the contact point of the middle
// of the finger's tip row on the contact plane: the tips' apex lines lie in x_F = 0,
// the contact plane is z_F = 0, the base face the tips stand on is x_F = −h_t. In the
// gripper frame of SPEC §2, finger 1 has x_F = x_g, y_F = y_g (its tip CP1 at lateral
// offset 0); finger 2 has x_F = −x_g, y_F = −y_g (tips CP2, CP3 at ±d_f/2). The mount
// datum (where the finger meets the gripper) is datum_height() above the contact plane:
// with the gripper's finger datum at z_c + datum_height(), the contact points lie on the
// contact plane z_c.
//
// OpenCASCADE types stay out of this header.
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fingerforge/cad/solid.hpp"
#include "fingerforge/core/finger_shape.hpp"
#include "fingerforge/part/mesh.hpp"
#include "fingerforge/part/readers.hpp"

namespace fingerforge {

// ---------------------------------------------------------------------------------------
// What to build (docs/fingers.md): the design's FingerShape (fingerforge/core/finger_shape.hpp,
// built from the job's finger.* keys by finger_shape()), with the checks that it can be printed.

// The flat mount's flange: `base_length` is the finger's (the flange is as long); InputError
// naming "<field>.<key>", the value and the limit.
void validate_flat_mount(const FlatMount& flat, const std::string& field, double base_length);

// kTipEdgeMargin and kTipGapMin are in fingerforge/core/settings.hpp: the job checks them too.
inline constexpr double kHandClearance = 2.0;  // mm between the part's top and the mount

// One design to build: its shape (d_f, h_t, the tips, the base and the mount) and, when known,
// the grasp depth the mount must clear.
struct FingerDesign {
  FingerShape shape;
  std::optional<double> grasp_depth;  // δ, mm below the part's top (SPEC §1); when given,
                                      // the mount must clear the part's top by kHandClearance

  // Every value buildable: d_f inside [min_d_f, max_d_f], h_t > 0, every tip on the base and
  // clear of its neighbours, the mount valid and above the part's top. InputError
  // "<field>.<key>: …" (field "finger" for the job).
  void validate(const std::string& field = "finger") const;
};

// ---------------------------------------------------------------------------------------
// Solids and measurement

// Each finger's solid has a tip for each tip of design.shape's list for that finger
// (FingerShape::tip_offsets_F: y_F = y_g on finger 1, −y_g on finger 2); SPEC §2's design has
// one on finger 1 (CP1) and two on finger 2 (CP2, CP3).

// Properties of the exact solid (B-rep) in frame F.
using FingerSolidInfo = SolidInfo;  // com_mm in the finger frame F
// Builds finger 1 or 2 and measures it. InputError for an unbuildable design or a
// finger number other than 1 or 2.
[[nodiscard]] FingerSolidInfo finger_solid_info(const FingerDesign& design, int finger);

// What the exported mesh says about the tips (frame F), measured, not recalled: the
// base face is the largest planar face facing +x_F; the tips are what stands proud of
// it within the tips' height; each tip's axis is the middle of its lateral extent.
struct FingerMeasurement {
  std::vector<double> tip_offsets_mm;  // lateral offset of each tip, ascending
  double tip_distance_mm = 0.0;        // outermost tip to outermost tip (finger 2: d_f); 0 for one tip
  double tip_depth_mm = 0.0;           // apex to base face (h_t)
  double apex_x_mm = 0.0;              // the tips' apex (0 by construction)
  double contact_plane_z_mm = 0.0;     // mid-height of the tips (0 by construction)
  double tip_height_mm = 0.0;
};
// InputError when the mesh has no face facing +x or nothing stands proud of it.
[[nodiscard]] FingerMeasurement measure_finger_mesh(const TriangleMesh& mesh_F);

// ---------------------------------------------------------------------------------------
// Files

struct FingerWriteOptions {
  ReadOptions tessellation;  // the STL and 3MF are this tessellation of the written STEP
  bool preview = true;       // preview.png
};

struct FingerFile {
  int finger = 0;                 // 1 or 2
  std::filesystem::path step;     // <out_dir>/finger<n>.step (AP214, mm, frame F)
  std::filesystem::path stl;      // <out_dir>/finger<n>.stl (binary)
  std::filesystem::path threemf;  // <out_dir>/finger<n>.3mf (lib3mf, mm)
  FingerSolidInfo solid;
  std::size_t triangles = 0;     // of the STL / 3MF mesh
  double mesh_volume_mm3 = 0.0;  // of the STL / 3MF mesh
  FingerMeasurement measured;    // on the STL / 3MF mesh
};

struct FingerFiles {
  std::filesystem::path dir;
  std::array<FingerFile, kFingerCount> fingers;
  std::filesystem::path preview;   // <out_dir>/preview.png, empty when not drawn
  std::filesystem::path manifest;  // <out_dir>/fingers.json: the design, settings and measurements
};

// Validates the design, then writes finger1.step/.stl/.3mf, finger2.step/.stl/.3mf,
// preview.png and fingers.json into out_dir (created if missing). The STL and 3MF are
// the mesh that read_step gives for the written STEP, so all three agree as the loader
// sees them. The same design and options give byte-identical STEP, STL and 3MF (fixed
// STEP header, serial meshing, content-derived 3MF UUIDs). InputError naming the field
// for an unbuildable design, or the path when a file cannot be written.
FingerFiles write_fingers(const FingerDesign& design, const std::filesystem::path& out_dir,
                          const FingerWriteOptions& options = {});

inline constexpr const char* kFingerManifestName = "fingers.json";
inline constexpr const char* kFingerPreviewName = "preview.png";

}  // namespace fingerforge
