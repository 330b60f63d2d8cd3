#pragma once
// The pieces of fingerforge._core (docs/python.md), one file per area; module.cpp joins them.
#include <pybind11/pybind11.h>

namespace fingerforge::py_bindings {

namespace py = pybind11;

void init_part(py::module_& m);
void init_quality(py::module_& m);
void init_design(py::module_& m);

// A read-only NumPy view of `count` rows of `cols` values of type T at `data`, kept alive by
// `base` (the Python object that owns the storage): zero-copy, and the caller cannot write the
// library's data behind its back.
template <class T>
py::array_t<T> readonly_view(const T* data, std::size_t count, std::size_t cols, py::handle base);

// Polls Python's signal handlers from C++ that runs with the GIL released: true when a handler
// raised (Ctrl-C: KeyboardInterrupt), the error then kept to be raised once the C++ call has
// returned (rethrow()). Only the main thread runs signal handlers; elsewhere it never fires.
class SignalPoll {
 public:
  bool operator()();
  // Sets an error raised by a Python callback (with the GIL held) if none is kept yet. The kept
  // error is read and written only with the GIL held.
  void keep_current_error();
  [[nodiscard]] bool has_error() const { return static_cast<bool>(error_); }
  // With the GIL held: raises the kept error (throws error_already_set).
  [[noreturn]] void rethrow();

 private:
  std::exception_ptr error_;
};

}  // namespace fingerforge::py_bindings
