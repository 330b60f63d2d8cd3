#pragma once
// What every fuzz target shares (docs/reliability.md "Fuzzing"). A target's contract: any
// input gives a result or an InputError that names the input; any other exception, a
// sanitizer report, a crash or a hang is a finding.
//
// The same sources build two ways:
// - as libFuzzer targets (FINGERFORGE_FUZZ=ON, clang): the entry point is
//   LLVMFuzzerTestOneInput and an unexpected exception aborts, which libFuzzer reports as a
//   crash and saves the input;
// - into the replay test of the normal build (replay_test.cpp): FINGERFORGE_FUZZ_ENTRY
//   renames the entry point per target and FINGERFORGE_FUZZ_REPLAY makes an unexpected
//   exception propagate, so that the test names the file and the exception.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>

#include "fingerforge/core/error.hpp"

#ifndef FINGERFORGE_FUZZ_ENTRY
#define FINGERFORGE_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif
#ifndef FINGERFORGE_FUZZ_REPLAY
#define FINGERFORGE_FUZZ_REPLAY 0
#endif

namespace fingerforge::fuzz {

// A broken contract that is not an exception escaping (a bad result, an error message that
// does not name the input).
[[noreturn]] inline void violation(const std::string& what) {
#if FINGERFORGE_FUZZ_REPLAY
  throw std::logic_error("fuzz contract: " + what);
#else
  std::fprintf(stderr, "fuzz contract violated: %s\n", what.c_str());
  std::abort();
#endif
}

// Runs `f`; an InputError is the expected refusal and must start with "<prefix>" (the
// source name, so that the user sees which input is wrong) unless `prefix` is empty.
template <class F>
void result_or_input_error(std::string_view prefix, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string_view msg = e.what();
    if (msg.size() <= prefix.size() || msg.substr(0, prefix.size()) != prefix) {
      violation("InputError without the prefix '" + std::string(prefix) + "': " + std::string(msg));
    }
  }
#if !FINGERFORGE_FUZZ_REPLAY
  catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: unexpected exception %s escaped: %s\n", typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: an exception not derived from std::exception escaped\n");
    std::abort();
  }
#endif
}

inline std::string_view bytes(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace fingerforge::fuzz
