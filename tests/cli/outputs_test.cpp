// Issue 13, answers a designer can act on: an output folder holds only the outputs of the
// run its result.json describes; a progress bar with an ETA on a terminal; exit status 3
// when no design is feasible; command-line errors in the documented form with status 2;
// warnings that name their part; a summary whose columns and counts read right.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fingerforge/design/run.hpp"
#include "fingerforge/part/readers.hpp"
#include "support/support.hpp"

namespace fingerforge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// --- Defect 5: every command-line error as "fingerforge: error: …" with status 2.

TEST(CommandLine, Defect5_OptionErrorsPrintTheDocumentedFormAndExit2) {
  const auto expect = [](const std::string& args, const std::string& what) {
    const auto r = test::run_fingerforge(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("fingerforge: error: ", 0), 0u) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": one line\n" << r.err;
  };
  expect("validate", "validate: result_dir is required");                                 // missing argument
  expect("design job.yaml --threads x", "design: --threads: expected a whole number, found 'x' (see fingerforge design --help)");  // a bad number
  expect("design job.yaml --frobnicate", "design: The following argument was not expected: --frobnicate");
  expect("report", "report: db is required");
  expect("desing job.yaml",
         "unknown command 'desing'; did you mean 'design'? (commands: inspect, parts, demo, quality, design, finger, "
         "report, bench, validate; see fingerforge --help)");
  expect("frobnicate", "unknown command 'frobnicate' (commands: inspect,");
  expect("", "A subcommand is required");
  expect("--frobnicate", "unknown option '--frobnicate': before the command only --help and --version are understood");
  expect("--threads 2 design", "unknown option '--threads'");
  // Help and version still print and exit 0.
  for (const char* ok : {"--help", "design --help", "validate --help", "--version"}) {
    const auto r = test::run_fingerforge(ok);
    EXPECT_EQ(r.exit_code, 0) << ok << "\n" << r.err;
    EXPECT_FALSE(r.out.empty()) << ok;
    EXPECT_EQ(r.err.find("error"), std::string::npos) << ok << "\n" << r.err;
  }
}

}  // namespace
}  // namespace fingerforge
