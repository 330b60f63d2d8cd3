#pragma once
// What `design` and `demo` print around a run.
#include <cstdio>

#include "fingerforge/design/run.hpp"

namespace fingerforge::cli {

// Each part's load warnings, named by the part's name in the job.
inline void print_part_warnings(const DesignRun& run) {
  for (const PreparedPart& p : run.parts) {
    for (const Warning& w : p.part.warnings) {
      std::fprintf(stderr, "warning: %s: %s\n", p.spec.name.c_str(), w.message.c_str());
    }
  }
}

}  // namespace fingerforge::cli
