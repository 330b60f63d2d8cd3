#pragma once
// Each subcommand registers itself on the application; the callback parses, calls one
// library function, and prints (CONVENTIONS habit 13).
#include <cstddef>
#include <filesystem>
#include <string>

namespace CLI {
class App;
}

namespace fingerforge::cli {

// The exit statuses (README "Commands", docs/design.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;         // a bug: an unexpected exception
inline constexpr int kExitBadInput = 2;         // bad input, a bad option or command
inline constexpr int kExitNoFeasibleDesign = 3; // design ran, but no fingertip design grasps every part

// Thrown by a command that finished (and printed everything) but must end with a status
// other than 0; main returns it.
struct ExitStatus {
  int status = kExitOk;
};

// Writes the demo parts into DIR/parts and the demo job over them, DIR/demo.yaml, and returns
// its path (cmd_demo.cpp): `demo` runs it, `bench` without a job times it. `parts`: how many
// parts were written. InputError without OpenCASCADE.
std::string write_demo_job(const std::filesystem::path& dir, std::size_t* parts = nullptr);

void add_inspect_command(CLI::App& app);
void add_parts_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_quality_command(CLI::App& app);
void add_design_command(CLI::App& app);
void add_finger_command(CLI::App& app);
void add_report_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_validate_command(CLI::App& app);

}  // namespace fingerforge::cli
