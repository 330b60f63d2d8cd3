// fingerforge parts --out DIR: writes the demo part set (STEP, STL, manifest.json).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "fingerforge/core/error.hpp"

#ifdef FINGERFORGE_HAVE_OCCT
#include "fingerforge/cad/demo_parts.hpp"
#endif

namespace fingerforge::cli {

namespace {

struct PartsArgs {
  std::string out;
  std::vector<std::string> only;
  double chordal_deflection_mm = 0.05;
  double angular_deflection_rad = 0.1;
};

void run_parts(const PartsArgs& args) {
#ifdef FINGERFORGE_HAVE_OCCT
  DemoPartOptions options;
  options.names = args.only;
  options.tessellation.chordal_deflection_mm = args.chordal_deflection_mm;
  options.tessellation.angular_deflection_rad = args.angular_deflection_rad;
  const auto files = write_demo_parts(args.out, options);
  for (const DemoPartFiles& f : files) {
    const Vec3 e = f.solid.bbox_mm.extents();
    std::printf("%-10s  bbox %6.1f x %6.1f x %5.1f mm  volume %9.0f mm3  mass %6.1f g (PLA %.2f g/cm3)  %s, %s\n",
                f.part.name.c_str(), e.x(), e.y(), e.z(), f.solid.volume_mm3, f.mass_g, f.part.density_g_per_cm3,
                f.step.filename().string().c_str(), f.stl.filename().string().c_str());
  }
  std::printf("wrote %zu demo parts to %s\n", files.size(), args.out.c_str());
#else
  (void)args;
  refuse_without_occt("parts", "generates the demo parts");
#endif
}

}  // namespace

void add_parts_command(CLI::App& app) {
  auto args = std::make_shared<PartsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "parts", "Write the demo part set (housing, cover, skew_plate, clip, rosette) as STEP and STL with a "
               "manifest.json (volume, PLA mass, friction 0.6)");
  cmd->add_option("--out", args->out, "Output folder (created if missing)")->required();
  cmd->add_option("--only", args->only, "Write only these parts (comma-separated names)")->delimiter(',');
  cmd->add_option("--chordal-deflection", args->chordal_deflection_mm,
                  "Chordal deflection of the STL tessellation, mm")
      ->capture_default_str();
  cmd->add_option("--angular-deflection", args->angular_deflection_rad,
                  "Angular deflection of the STL tessellation, rad")
      ->capture_default_str();
  cmd->callback([args] { run_parts(*args); });
}

}  // namespace fingerforge::cli
