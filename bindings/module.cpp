// The minimax_track._core extension: C++ errors become minimax_track.errors exceptions.
#include <pybind11/pybind11.h>

#include <algorithm>

#include "minimax_track/error.hpp"
#include "registry.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of minimax_track (use the minimax_track package, not this module)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mt::Error& e) {
      py::object make = py::module_::import("minimax_track.errors").attr("_make");
      py::object exc = make(mt::code_name(e.code()), e.what());
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(exc.ptr())), exc.ptr());
    }
  });
  auto& list = mt_bind::binders();
  std::stable_sort(list.begin(), list.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& entry : list) entry.second(m);
}
