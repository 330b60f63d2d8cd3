// libFuzzer target: the design job reader, parse_job. It only reads text: part files stay
// paths (resolved against base_dir, never opened), so nothing touches the file system. A
// job it returns must pass Job::validate(), the check a job built in code goes through.
#include <filesystem>

#include "fingerforge/design/job.hpp"
#include "fuzz_target.hpp"

extern "C" int FINGERFORGE_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path base = fs::temp_directory_path() / "fingerforge-fuzz-job";  // never created
  fingerforge::fuzz::result_or_input_error("fuzz.yaml:", [&] {
    const fingerforge::Job job = fingerforge::parse_job(fingerforge::fuzz::bytes(data, size), "fuzz.yaml", base);
    try {
      job.validate();
    } catch (const fingerforge::InputError& e) {
      fingerforge::fuzz::violation(std::string("parse_job returned a job that validate() refuses: ") + e.what());
    }
    for (const fingerforge::PartSpec& p : job.parts) {
      if (p.file.empty() || (!p.file.is_absolute() && p.file.parent_path().empty())) {
        fingerforge::fuzz::violation("part '" + p.name + "' has no resolved file path");
      }
    }
  });
  return 0;
}
