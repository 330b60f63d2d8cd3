// fingerforge: three-contact fingertip design for parallel-jaw grippers.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fingerforge: designs three-contact fingertips for a parallel-jaw gripper and plans the grasps "
               "for a set of parts (Hota et al., Robotics 13(5) 74, 2024)."};
  app.set_version_flag("--version", std::string(fingerforge::kVersion) + " (" + fingerforge::kGitRevision + ")");
  app.require_subcommand(1);
  fingerforge::cli::add_inspect_command(app);
  fingerforge::cli::add_parts_command(app);
  fingerforge::cli::add_demo_command(app);
  fingerforge::cli::add_quality_command(app);
  fingerforge::cli::add_design_command(app);
  fingerforge::cli::add_finger_command(app);
  fingerforge::cli::add_report_command(app);
  fingerforge::cli::add_bench_command(app);
  fingerforge::cli::add_validate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const fingerforge::InputError& e) {
    std::fprintf(stderr, "fingerforge: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fingerforge: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
