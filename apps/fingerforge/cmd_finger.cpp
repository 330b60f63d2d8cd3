// fingerforge finger --d-f 33 --out DIR: the printable finger pair for one design (issue 6).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <string>
#include <type_traits>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/fields.hpp"
#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "fingerforge/store/store.hpp"
#include "options.hpp"

#ifdef FINGERFORGE_HAVE_OCCT
#include "fingerforge/cad/finger.hpp"
#include "fingerforge/cad/robot.hpp"
#endif

namespace fingerforge::cli {

namespace {

struct FingerArgs {
  double d_f = 0.0;
#ifdef FINGERFORGE_HAVE_OCCT
  FingerSettings finger;  // the options write straight into it: the job's field list and defaults
  GripperSettings gripper;  // --robot: the hand (gripper.hand.* as --hand-*, gripper.force as --force)
#endif
#ifndef FINGERFORGE_HAVE_OCCT
  std::string mount = "franka";
#endif
  double grasp_depth = -1.0;
  std::string out = "fingers";
  bool no_preview = false;
  bool robot = false;
};

#ifdef FINGERFORGE_HAVE_OCCT
// One option per field of a settings struct with a field list (core/fields.hpp), named as its
// job key with '-' for '_' and documented by its doc line; a nested struct's fields (the flat
// mount's) are options of their own names, without the struct's.
template <class Settings>
struct ShapeOptions {
  CLI::App* cmd;
  Settings& settings;
  const char* prefix = "--";
  template <class S, class T>
  void operator()(const char* name, T S::*member, const FieldInfo& info = {}) {
    static_assert(std::is_same_v<S, Settings>);
    if constexpr (Described<T>) {
      ShapeOptions<T> nested{cmd, settings.*member, prefix};
      T::fields(nested);
    } else {
      std::string option = std::string(prefix) + name;
      std::replace(option.begin(), option.end(), '_', '-');
      std::string doc = info.doc;
      if (!info.choices.empty()) {
        doc = "one of:";
        for (const char* c : info.choices) doc += std::string(" ") + c;
      }
      cmd->add_option(option, settings.*member, doc)->capture_default_str();
    }
  }
};

void run_finger(const FingerArgs& a) {
  const std::string& mount = a.finger.shape.mount;
  if (!parse_mount(mount)) throw InputError("--mount: expected 'franka' or 'flat', found '" + mount + "'");
  FingerDesign d;
  d.shape = finger_shape(a.finger, a.d_f);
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
  if (a.robot) {
    a.gripper.validate("gripper");
    // An unset opening bound is physical's (0 and 80 mm).
    const RobotModel model = robot_model(d, a.gripper, Method::physical);
    const RobotFiles robot = write_robot(model, files, files.dir / kRobotDirName);
    std::printf("robot: %s with these fingers (finger masses %.2f g and %.2f g) as %s and %s in %s\n",
                model.hand.name.c_str(), model.fingers[0].mass * 1e3, model.fingers[1].mass * 1e3,
                robot.urdf.filename().string().c_str(), robot.mjcf.filename().string().c_str(),
                robot.dir.string().c_str());
  }
}
#endif

}  // namespace

void add_finger_command(CLI::App& app) {
  auto a = std::make_shared<FingerArgs>();
  CLI::App* cmd = app.add_subcommand(
      "finger", "Write the printable finger pair for one design: finger1/finger2 as STEP, STL and 3MF, and a preview");
#ifdef FINGERFORGE_HAVE_OCCT
  cmd->add_option("--d-f", a->d_f, "tip distance d_f on finger 2, centre to centre (mm)")->required();
  cmd->add_option("--tip-depth", a->finger.tip_depth, "h_t: how far the tips stand proud of the base face (mm)")
      ->capture_default_str();
  // finger.shape's keys of the job file, from their field list: a new key is an option too.
  ShapeOptions<FingerShapeSettings> shape{cmd, a->finger.shape};
  FingerShapeSettings::fields(shape);
  cmd->add_flag("--robot", a->robot,
                "also write the hand with these fingers as URDF and MJCF into OUT/robot (docs/robot-export.md)");
  // gripper.hand's keys of the job file, as --hand-<key>; the flat mount's stroke and effort.
  ShapeOptions<GripperSettings::Hand> hand{cmd, a->gripper.hand, "--hand-"};
  GripperSettings::Hand::fields(hand);
  cmd->add_option("--force", a->gripper.force, "--robot, flat mount: the finger joints' effort (N, gripper.force)")
      ->capture_default_str();
  cmd->add_option("--opening-min", a->gripper.opening_min, "--robot, flat mount: the jaw's smallest opening (mm)");
  cmd->add_option("--opening-max", a->gripper.opening_max, "--robot, flat mount: the jaw's largest opening (mm)");
#else
  cmd->add_option("--d-f", a->d_f, "tip distance d_f on finger 2 (mm)");
  cmd->add_option("--mount", a->mount, "gripper interface: franka (the Franka Hand) or flat");
#endif
  cmd->add_option("--grasp-depth", a->grasp_depth, "δ below the part's top (mm): check that the mount clears it");
  cmd->add_option("--out", a->out, "output folder (default: fingers)");
  cmd->add_flag("--no-preview", a->no_preview, "do not draw preview.png");
  cmd->callback([a] {
#ifdef FINGERFORGE_HAVE_OCCT
    run_finger(*a);
#else
    (void)a;
    refuse_without_occt("finger", "builds the finger solids");
#endif
  });
}

}  // namespace fingerforge::cli
