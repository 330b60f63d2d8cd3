// The fuzz targets' seed corpora (build output: the target fuzz_corpus writes them into the
// build tree) and regression inputs, replayed in every normal test run (docs/reliability.md
// "Fuzzing"): the same LLVMFuzzerTestOneInput sources, each built with its entry point renamed
// (FINGERFORGE_FUZZ_ENTRY) and with an unexpected exception propagating
// (FINGERFORGE_FUZZ_REPLAY), so that a failure names the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iostream>
#include <ostream>
#include <string>
#include <typeinfo>
#include <vector>

#include "support/support.hpp"

extern "C" int fingerforge_fuzz_stl(const std::uint8_t* data, std::size_t size);
extern "C" int fingerforge_fuzz_obj(const std::uint8_t* data, std::size_t size);
extern "C" int fingerforge_fuzz_ply(const std::uint8_t* data, std::size_t size);
extern "C" int fingerforge_fuzz_off(const std::uint8_t* data, std::size_t size);
extern "C" int fingerforge_fuzz_job(const std::uint8_t* data, std::size_t size);
extern "C" int fingerforge_fuzz_quality(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

struct Target {
  const char* name;
  int (*entry)(const std::uint8_t*, std::size_t);
};

// libFuzzer runs a target with -timeout=10; a replayed input gets twice that here, since the
// normal build is not the only thing running.
constexpr double kMaxSecondsPerInput = 20.0;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename().string().front() != '.') out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Names the target in ctest's listing (instead of the struct's bytes).
void PrintTo(const Target& t, std::ostream* os) { *os << t.name; }

class FuzzReplay : public testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, SeedCorpusAndRegressionsGiveAResultOrInputError) {
  const Target& t = GetParam();
  const fs::path corpus = fs::path(FINGERFORGE_FUZZ_CORPUS_DIR) / t.name;
  const std::vector<fs::path> seeds = files_in(corpus);
  const std::vector<fs::path> regressions = files_in(fs::path(FINGERFORGE_FUZZ_REGRESSIONS_DIR) / t.name);
  EXPECT_FALSE(seeds.empty()) << "no seed corpus in " << corpus << " (the build's target fuzz_corpus writes it)";
  std::vector<fs::path> all = seeds;
  all.insert(all.end(), regressions.begin(), regressions.end());
  for (const fs::path& p : all) {
    const std::string data = fingerforge::test::read_text(p);
    const auto start = std::chrono::steady_clock::now();
    try {
      (void)t.entry(reinterpret_cast<const std::uint8_t*>(data.data()), data.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << p << ": " << typeid(e).name() << " escaped: " << e.what();
    } catch (...) {
      ADD_FAILURE() << p << ": an exception not derived from std::exception escaped";
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(s, kMaxSecondsPerInput) << p << " took " << s << " s";
  }
  std::cout << t.name << ": " << seeds.size() << " seeds, " << regressions.size() << " regressions\n";
}

INSTANTIATE_TEST_SUITE_P(fuzz, FuzzReplay,
                         testing::Values(Target{"stl", fingerforge_fuzz_stl}, Target{"obj", fingerforge_fuzz_obj},
                                         Target{"ply", fingerforge_fuzz_ply}, Target{"off", fingerforge_fuzz_off},
                                         Target{"job", fingerforge_fuzz_job},
                                         Target{"quality", fingerforge_fuzz_quality}),
                         [](const testing::TestParamInfo<Target>& info) { return std::string(info.param.name); });

}  // namespace
