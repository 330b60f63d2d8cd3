// fingerforge finger --d-f 33 --out DIR: the printable finger pair for one design (issue 6).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/store/store.hpp"

#ifdef FINGERFORGE_HAVE_OCCT
#include "fingerforge/cad/finger.hpp"
#endif

namespace fingerforge::cli {

namespace {

struct FingerArgs {
  double d_f = 0.0;
#ifdef FINGERFORGE_HAVE_OCCT
  FingerSettings finger;  // the options write straight into it: the job's field list and defaults
#endif
  std::string mount = "franka";
  double grasp_depth = -1.0;
  std::string out = "fingers";
  bool no_preview = false;
};

#ifdef FINGERFORGE_HAVE_OCCT
void run_finger(const FingerArgs& a) {
  if (!parse_mount(a.mount)) throw InputError("--mount: expected 'franka' or 'flat', found '" + a.mount + "'");
  FingerSettings finger = a.finger;
  finger.shape.mount = a.mount;
  FingerDesign d;
  d.shape = finger_shape(finger, a.d_f);
  if (a.grasp_depth >= 0.0) d.grasp_depth = a.grasp_depth;
  FingerWriteOptions opt;
  opt.preview = !a.no_preview;
  const FingerFiles files = write_fingers(d, a.out, opt);
  for (const FingerFile& f : files.fingers) {
    std::printf("finger %d: %s, %s, %s (volume %.1f mm3, %zu triangles; measured tip depth %.4f mm", f.finger,
                f.step.filename().string().c_str(), f.stl.filename().string().c_str(),
                f.threemf.filename().string().c_str(), f.solid.volume_mm3, f.triangles, f.measured.tip_depth_mm);
    if (f.measured.tip_offsets_mm.size() > 1) std::printf(", tip distance %.4f mm", f.measured.tip_distance_mm);
    std::printf(")\n");
  }
  std::printf("fingers for d_f = %g mm, h_t = %g mm (mount %s, datum %g mm above the contact plane) in %s\n",
              d.shape.d_f, d.shape.tip_depth, mount_name(d.shape.mount), d.shape.datum_height(),
              files.dir.string().c_str());
}
#endif

}  // namespace

void add_finger_command(CLI::App& app) {
  auto a = std::make_shared<FingerArgs>();
  CLI::App* cmd = app.add_subcommand(
      "finger", "Write the printable finger pair for one design: finger1/finger2 as STEP, STL and 3MF, and a preview");
#ifdef FINGERFORGE_HAVE_OCCT
  FingerShapeSettings& g = a->finger.shape;
  FlatMount& f = g.flat;
  cmd->add_option("--d-f", a->d_f, "tip distance d_f on finger 2, centre to centre (mm)")->required();
  cmd->add_option("--tip-depth", a->finger.tip_depth, "h_t: how far the tips stand proud of the base face (mm)")
      ->capture_default_str();
  cmd->add_option("--tip-radius", g.tip_radius, "radius of the half-cylinder tips (mm)")->capture_default_str();
  cmd->add_option("--tip-height", g.tip_height, "height of the tips, centred on the contact plane (mm)")
      ->capture_default_str();
  cmd->add_option("--base-length", g.base_length, "lateral length of the finger, along the tip row (mm)")
      ->capture_default_str();
  cmd->add_option("--base-width", g.base_width, "thickness of the base plate behind the base face (mm)")
      ->capture_default_str();
  cmd->add_option("--base-height", g.base_height, "from the tips' bottom up to the mount datum (mm)")
      ->capture_default_str();
  cmd->add_option("--bolts-lateral", f.bolts_lateral, "flat mount: bolt holes across the finger")
      ->capture_default_str();
  cmd->add_option("--bolts-depth", f.bolts_depth, "flat mount: rows of bolt holes")->capture_default_str();
  cmd->add_option("--bolt-pitch-lateral", f.bolt_pitch_lateral, "flat mount: hole pitch across (mm)")
      ->capture_default_str();
  cmd->add_option("--bolt-pitch-depth", f.bolt_pitch_depth, "flat mount: row pitch (mm)")->capture_default_str();
  cmd->add_option("--bolt-hole-diameter", f.bolt_hole_diameter, "flat mount: clearance hole (mm)")
      ->capture_default_str();
  cmd->add_option("--counterbore-diameter", f.counterbore_diameter, "flat mount: counterbore, 0 for none (mm)")
      ->capture_default_str();
#else
  cmd->add_option("--d-f", a->d_f, "tip distance d_f on finger 2 (mm)");
#endif
  cmd->add_option("--mount", a->mount, "gripper interface: franka (the Franka Hand) or flat")->capture_default_str();
  cmd->add_option("--grasp-depth", a->grasp_depth, "δ below the part's top (mm): check that the mount clears it");
  cmd->add_option("--out", a->out, "output folder (default: fingers)");
  cmd->add_flag("--no-preview", a->no_preview, "do not draw preview.png");
  cmd->callback([a] {
#ifdef FINGERFORGE_HAVE_OCCT
    run_finger(*a);
#else
    (void)a;
    throw InputError(
        "finger: this fingerforge was built without OpenCASCADE, which builds the finger solids; "
        "install libocct-*-dev and rebuild");
#endif
  });
}

}  // namespace fingerforge::cli
