// A design job run from code (fingerforge::fingerforge, include/fingerforge/pipeline/pipeline.hpp):
// the same call `fingerforge design` makes, with the fingers and the report left out. Prints the
// run's closing summary (the chosen design, FS and each part's grasp), as the CLI does.
//   design_job JOB.yaml OUT_DIR
#include <cstdio>
#include <exception>
#include <string>

#include "fingerforge/core/error.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  using namespace fingerforge;
  if (argc != 3) {
    std::fprintf(stderr, "usage: design_job JOB.yaml OUT_DIR\n");
    return 2;
  }
  try {
    const Job job = read_job(argv[1]);
    PipelineOptions options;
    options.design.out_dir = argv[2];
    options.fingers = false;
    options.report = false;
    const PipelineResult result = run_job(job, options);
    std::printf("%s", summary_text(result.run).c_str());
    std::printf("computed_rows %llu\n", static_cast<unsigned long long>(result.run.computed_rows));
    return 0;
  } catch (const InputError& e) {
    std::fprintf(stderr, "design_job: %s\n", e.what());
    return 2;
  }
}
