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

#include "fingerforge/core/settings.hpp"
#include "fingerforge/part/mesh.hpp"
#include "fingerforge/part/readers.hpp"

namespace fingerforge {

// ---------------------------------------------------------------------------------------
// Settings (job keys finger.*; docs/fingers.md). Plain structs with defaults and a
// validate() naming the field, the value and the limit (CONVENTIONS habit 6).

enum class FingerMount {
  franka,  // the Franka Hand's finger interface (the gripper the paper used)
  flat,    // a generic flat flange with a settable bolt pattern
};
[[nodiscard]] const char* mount_name(FingerMount mount);
// "franka" or "flat"; nullopt otherwise.
[[nodiscard]] std::optional<FingerMount> parse_mount(std::string_view name);

// The flat mount: a horizontal flange on top of the finger, its top face the mount
// datum, reaching `plate_depth` behind the finger's base plate; a rectangular grid of
// vertical bolt holes through the overhang, counterbored from below (the bolts go up
// into the gripper jaw).
struct FlatMountSettings {
  // Job keys finger.flat.<name>.
  double plate_thickness = 6.0;       // mm, vertical
  double plate_depth = 12.0;          // mm, the overhang behind the base plate
  int bolts_lateral = 2;              // holes across the finger (along y_F)
  int bolts_depth = 1;                // rows along the closing direction
  double bolt_pitch_lateral = 20.0;   // mm, centre to centre
  double bolt_pitch_depth = 6.0;      // mm, centre to centre (when rows > 1)
  double bolt_hole_diameter = 3.4;    // mm, M3 clearance
  double counterbore_diameter = 6.5;  // mm, from the flange's underside; 0: none
  double counterbore_depth = 3.5;     // mm
  // `base_length` is the finger's (the flange is as long); InputError naming
  // "<field>.<key>", the value and the limit.
  void validate(const std::string& field, double base_length) const;
};

struct FingerGeometry {
  double tip_radius = 1.0;                  // finger.tip_radius, mm: the half-cylinder's radius
  double tip_height = 4.0;                  // finger.tip_height, mm: along z, centred on the contact plane
  double base_length = 44.0;                // finger.base_length, mm: lateral (y_F), along the tip row
  double base_width = 6.0;                  // finger.base_width, mm: plate thickness behind the base face
  double base_height = 47.0;                // finger.base_height, mm: from the tips' bottom up to the datum
  FingerMount mount = FingerMount::franka;  // finger.mount
  FlatMountSettings flat;                   // finger.flat.*, used when mount is flat

  // The mount datum's height above the contact plane: base_height − tip_height/2. The
  // default, 45 mm, is the Franka Hand's own fingertip depth (TCP 103.4 mm below the hand
  // frame, finger joints at 58.4 mm), so the robot's stock TCP stays valid.
  [[nodiscard]] double datum_height() const { return base_height - tip_height / 2.0; }
  // The largest d_f whose two tips fit on the base: base_length − 2·tip_radius − 2·kTipEdgeMargin.
  [[nodiscard]] double max_d_f() const;
  // The smallest d_f that leaves a printable gap between the tips: 2·tip_radius + kTipGapMin.
  [[nodiscard]] double min_d_f() const;
  // InputError "<field>.<key>: …" naming the value and the limit.
  void validate(const std::string& field) const;
};

// The job's finger shape (core settings, job keys finger.*) as a FingerGeometry;
// InputError "finger.mount: …" for an unknown mount.
[[nodiscard]] FingerGeometry finger_geometry(const FingerShapeSettings& shape);

// kTipEdgeMargin and kTipGapMin are in fingerforge/core/settings.hpp: the job checks them too.
inline constexpr double kHandClearance = 2.0;  // mm between the part's top and the mount

// One design to build: the design parameter d_f (SPEC §2), the tip depth h_t (§5.2) and
// the shape settings.
struct FingerDesign {
  double d_f = 33.0;                  // mm, CP2–CP3 centre to centre on finger 2
  double tip_depth = 3.0;             // h_t, mm: the tips stand this far proud of the base face
  std::optional<double> grasp_depth;  // δ, mm below the part's top (SPEC §1); when given,
                                      // the mount must clear the part's top by kHandClearance
  FingerGeometry geometry;

  // Every value buildable: d_f inside [min_d_f, max_d_f], h_t > 0, the geometry valid, the
  // mount above the part's top. InputError "<field>.<key>: …" (field "finger" for the job).
  void validate(const std::string& field = "finger") const;
};

// ---------------------------------------------------------------------------------------
// Solids and measurement

// Finger 1 has one tip (CP1), finger 2 has two (CP2, CP3).
inline constexpr int kFingerCount = 2;

// The lateral offsets (y_F) of a finger's tips: {0} for finger 1, {−d_f/2, +d_f/2} for finger 2.
[[nodiscard]] std::vector<double> tip_offsets(const FingerDesign& design, int finger);

// Properties of the exact solid (B-rep) in frame F.
struct FingerSolidInfo {
  bool valid = false;      // BRepCheck_Analyzer found no defect
  std::size_t solids = 0;  // 1 for a buildable design
  std::size_t faces = 0;
  double volume_mm3 = 0.0;  // BRepGProp
  Box3 bbox_mm;             // tight box of the exact geometry
};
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
