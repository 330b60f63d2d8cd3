#include "fingerforge/core/error.hpp"

#include <cstdio>
#include <cstdlib>

namespace fingerforge {

void assertion_failed(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "fingerforge: internal error: %s (%s) at %s:%d\n", msg, expr, file, line);
  std::abort();
}

}  // namespace fingerforge
