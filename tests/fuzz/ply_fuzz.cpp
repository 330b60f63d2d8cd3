// libFuzzer target: the PLY reader, then the part pipeline (reader_fuzz.hpp).
#include "reader_fuzz.hpp"

extern "C" int FINGERFORGE_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  fingerforge::fuzz::run_reader(fingerforge::fuzz::bytes(data, size), "fuzz.ply", fingerforge::FileFormat::ply,
                                [](std::string_view d, const std::string& s) { return fingerforge::parse_ply(d, s); });
  return 0;
}
