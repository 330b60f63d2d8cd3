// Writes default_job_yaml() — what `fingerforge design --print-defaults` prints — to the file
// named by its one argument: the job seed print_defaults.yaml, which the build hands to
// make_corpus.py (CMakeLists.txt). A tool of its own so that the fuzz build, which builds
// only the fuzz targets, need not build the CLI.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "fingerforge/design/job.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_job_defaults FILE\n";
    return 2;
  }
  std::ofstream f(argv[1], std::ios::binary);
  f << fingerforge::default_job_yaml();
  f.close();
  if (!f) {
    std::cerr << "fuzz_job_defaults: cannot write " << argv[1] << "\n";
    return 1;
  }
  return 0;
}
