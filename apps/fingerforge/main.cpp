// fingerforge: three-contact fingertip design for parallel-jaw grippers.
//
// Exit status (README "Commands"): 0 done; 1 an internal error; 2 bad input or a bad
// command line; 3 a design run that found no feasible design (after its summary).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/version.hpp"
#ifdef FINGERFORGE_HAVE_SIM
#include "fingerforge/sim/model.hpp"
#endif
#ifdef FINGERFORGE_HAVE_MPI
#include "fingerforge/cluster/cluster.hpp"
#endif

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The first argument names the command; anything else is refused here, with the nearest
// command name, rather than by CLI11's "arguments were not expected".
std::string unknown_command_message(const CLI::App& app, const std::string& word) {
  std::string list, nearest;
  std::size_t best = 3;  // suggest only names within two edits
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    const std::string& name = sub->get_name();
    list += (list.empty() ? "" : ", ") + name;
    const std::size_t d = edit_distance(word, name);
    if (d < best) {
      best = d;
      nearest = name;
    }
  }
  std::string m = "unknown command '" + word + "'";
  if (!nearest.empty()) m += "; did you mean '" + nearest + "'?";
  return m + " (commands: " + list + "; see fingerforge --help)";
}

// CLI11's "Could not convert: --threads = x" as "--threads: expected a whole number, found
// 'x'", from the option's type.
std::string parse_error_text(const CLI::App* cmd, const CLI::ParseError& e) {
  const std::string what = e.what();
  const std::string head = "Could not convert: ";
  const std::size_t eq = what.find(" = ");
  if (dynamic_cast<const CLI::ConversionError*>(&e) == nullptr || what.rfind(head, 0) != 0 || eq == std::string::npos) {
    return what;
  }
  const std::string name = what.substr(head.size(), eq - head.size());
  const std::string value = what.substr(eq + 3);
  std::string type = "a value of another kind";
  if (cmd != nullptr) {
    try {
      const std::string t = cmd->get_option(name)->get_type_name();
      if (t == "INT" || t == "UINT") type = "a whole number";
      if (t == "FLOAT") type = "a number";
    } catch (const CLI::Error&) {
    }
  }
  return name + ": expected " + type + ", found '" + value + "'";
}

int run_cli(int argc, char** argv);

}  // namespace

// Under mpirun (docs/scaling.md) every rank runs main: rank 0 is the fingerforge a user runs;
// the others serve `design`'s search and the trials of `design --verify/--validate` and
// `validate`, and run no other command. An error on rank 0 ends every
// rank (MPI_Abort), so that no rank waits for a message that will not come.
int main(int argc, char** argv) {
#ifdef FINGERFORGE_HAVE_MPI
  fingerforge::cluster::Session session(argc, argv);
  if (session.active() && session.rank() > 0) {
    if (argc < 2 || (std::string(argv[1]) != "design" && std::string(argv[1]) != "validate")) {
      return fingerforge::cli::kExitOk;
    }
    try {
      (void)run_cli(argc, argv);
    } catch (...) {
    }
    return fingerforge::cli::kExitOk;
  }
  const int status = run_cli(argc, argv);
  if (session.active() && status != fingerforge::cli::kExitOk && status != fingerforge::cli::kExitNoFeasibleDesign) {
    std::fflush(stdout);
    std::fflush(stderr);
    session.abort(status);
  }
  return status;
#else
  return run_cli(argc, argv);
#endif
}

namespace {

int run_cli(int argc, char** argv) {
#ifdef FINGERFORGE_HAVE_SIM
  fingerforge::sim::install_mujoco_error_handler();  // MuJoCo's fatal errors as exceptions (exit status 1)
#endif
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
  const auto is_command = [&app](const std::string& word) {
    return !app.get_subcommands([&word](const CLI::App* sub) { return sub->check_name(word); }).empty();
  };
  if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
    std::fprintf(stderr, "fingerforge: error: %s\n", unknown_command_message(app, argv[1]).c_str());
    return fingerforge::cli::kExitBadInput;
  }
  if (argc > 1 && argv[1][0] == '-') {
    const std::string opt = argv[1];
    if (opt != "-h" && opt != "--help" && opt != "--version") {
      std::fprintf(stderr, "fingerforge: error: unknown option '%s': before the command only --help and --version "
                   "are understood; the command's options follow it (see fingerforge --help)\n", opt.c_str());
      return fingerforge::cli::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --version: printed, status 0
  } catch (const CLI::ParseError& e) {
    // Every other command-line error in the documented form and status.
    const CLI::App* cmd = nullptr;
    for (const CLI::App* sub : app.get_subcommands()) cmd = sub;
    const std::string where = cmd != nullptr ? cmd->get_name() : std::string();
    std::fprintf(stderr, "fingerforge: error: %s%s (see fingerforge %s--help)\n", where.empty() ? "" : (where + ": ").c_str(),
                 parse_error_text(cmd, e).c_str(), where.empty() ? "" : (where + " ").c_str());
    return fingerforge::cli::kExitBadInput;
  } catch (const fingerforge::cli::ExitStatus& e) {
    return e.status;
  } catch (const fingerforge::InputError& e) {
    std::fprintf(stderr, "fingerforge: error: %s\n", e.what());
    return fingerforge::cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fingerforge: error: %s\n", e.what());
    return fingerforge::cli::kExitInternal;
  }
  return fingerforge::cli::kExitOk;
}

}  // namespace
