#pragma once
// What several subcommands share on the command line, worded once: --threads, --lp, and the
// refusal of a command that needs OpenCASCADE in a build without it.
#include <CLI/CLI.hpp>
#include <string>

#include "fingerforge/core/error.hpp"

namespace fingerforge::cli {

inline void add_threads_option(CLI::App* cmd, int& threads) {
  cmd->add_option("--threads", threads, "worker threads (default: all cores)");
}

inline void add_lp_option(CLI::App* cmd, std::string& lp) {
  cmd->add_option("--lp", lp, "LP solver: in-house (default) or clp (the COIN-OR reference)");
}

// InputError "<command>: this fingerforge was built without OpenCASCADE, which <does>; …".
[[noreturn]] inline void refuse_without_occt(const std::string& command, const std::string& does) {
  throw InputError(command + ": this fingerforge was built without OpenCASCADE, which " + does +
                   "; install libocct-*-dev and rebuild");
}

}  // namespace fingerforge::cli
