#pragma once
// The job file tests' fixture (tests/design/job*_test.cpp): the InputError text a job gives.
#include <string>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/job.hpp"

namespace fingerforge::test {

// The message of the InputError that parsing `yaml` (as "job.yaml" in "/jobs") throws, or ""
// when it parses.
inline std::string job_error(const std::string& yaml) {
  try {
    (void)parse_job(yaml, "job.yaml", "/jobs");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace fingerforge::test
