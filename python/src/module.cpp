// fingerforge._core: the compiled half of the Python package (issue 18 §1, docs/python.md).
// Errors map onto Python exceptions that carry the library's message: InputError (bad input,
// a ValueError) and Interrupted (a stopped design run); anything else is a RuntimeError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <exception>

#include "bindings.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/core/version.hpp"
#include "fingerforge/design/run.hpp"

namespace fingerforge::py_bindings {

template <class T>
py::array_t<T> readonly_view(const T* data, std::size_t count, std::size_t cols, py::handle base) {
  static const T kEmpty{};  // NumPy wants a pointer even for no rows; never written
  py::array_t<T> a({static_cast<py::ssize_t>(count), static_cast<py::ssize_t>(cols)},
                   {static_cast<py::ssize_t>(cols * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))},
                   count == 0 ? &kEmpty : data, base);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
template py::array_t<double> readonly_view(const double*, std::size_t, std::size_t, py::handle);
template py::array_t<std::uint32_t> readonly_view(const std::uint32_t*, std::size_t, std::size_t, py::handle);

bool SignalPoll::operator()() {
  py::gil_scoped_acquire gil;  // first: a callback on a worker may be setting error_ under it
  if (error_) return true;
  if (PyErr_CheckSignals() != 0) {
    error_ = std::make_exception_ptr(py::error_already_set());
    return true;
  }
  return false;
}

void SignalPoll::keep_current_error() {
  if (!error_) error_ = std::current_exception();
}

void SignalPoll::rethrow() {
  std::exception_ptr e = error_;
  error_ = nullptr;
  std::rethrow_exception(e);
}

}  // namespace fingerforge::py_bindings

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace fingerforge::py_bindings;
  m.doc() = "fingerforge's compiled core; use the fingerforge package, not this module.";
  m.attr("__version__") = fingerforge::kVersion;
  m.attr("git_revision") = fingerforge::kGitRevision;
#ifdef FINGERFORGE_HAVE_SIM
  m.attr("have_sim") = true;
#else
  m.attr("have_sim") = false;
#endif
#ifdef FINGERFORGE_HAVE_OCCT
  m.attr("have_cad") = true;
#else
  m.attr("have_cad") = false;
#endif
  static py::exception<fingerforge::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() = "Bad input: the message names the file or field, what was expected and what was found.";
  static py::exception<fingerforge::Interrupted> interrupted(m, "Interrupted", PyExc_RuntimeError);
  interrupted.doc() = "A design run stopped at a caller's request; what it computed is in its results store.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fingerforge::InputError& e) {
      input_error(e.what());
    } catch (const fingerforge::Interrupted& e) {
      interrupted(e.what());
    }
  });
  init_part(m);
  init_quality(m);
  init_design(m);
}
