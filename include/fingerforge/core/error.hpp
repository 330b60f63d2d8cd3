#pragma once
// The three kinds of failure (CONVENTIONS habit 5):
// - bad input throws InputError, whose message names the file or field, what was
//   expected and what was found;
// - a broken internal invariant is an assertion (FF_ASSERT);
// - an expected outcome (no contact, not force closure) is a status value, never an exception.
#include <stdexcept>
#include <string>

namespace fingerforge {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void assertion_failed(const char* expr, const char* file, int line, const char* msg);

}  // namespace fingerforge

#define FF_ASSERT(cond, msg)                                                     \
  do {                                                                           \
    if (!(cond)) ::fingerforge::assertion_failed(#cond, __FILE__, __LINE__, msg); \
  } while (false)
