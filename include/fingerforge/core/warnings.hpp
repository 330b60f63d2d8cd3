#pragma once
// Warnings raised while loading or computing, kept as data so that they can be printed,
// stored with a run and shown in the report.
#include <string>
#include <vector>

namespace fingerforge {

struct Warning {
  std::string code;     // stable identifier, e.g. "units", "degenerate_faces"
  std::string message;  // full sentence for a person
};

using Warnings = std::vector<Warning>;

}  // namespace fingerforge
