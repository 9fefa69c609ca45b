// The minimax_track._core extension: C++ errors become minimax_track.errors exceptions.
#include <pybind11/pybind11.h>

#include <algorithm>
#include <thread>

#include "minimax_track/linalg/cancel.hpp"
#include "minimax_track/linalg/error.hpp"
#include "registry.hpp"

namespace py = pybind11;

namespace {

std::thread::id g_main_thread;

// Ctrl-C reaches long C++ work through the core's cancel hook. Only Python's main thread
// runs signal handlers, so other threads (Monte Carlo workers) never take the GIL here.
bool python_interrupt_pending() {
  if (std::this_thread::get_id() != g_main_thread || Py_IsInitialized() == 0) return false;
  py::gil_scoped_acquire gil;
  return PyErr_CheckSignals() != 0;  // leaves the handler's exception set for the translator
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "C++ core of minimax_track (use the minimax_track package, not this module)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mt::Error& e) {
      if (e.code() == mt::ErrorCode::kCancelled) {
        if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
        return;
      }
      py::object make = py::module_::import("minimax_track.errors").attr("_make");
      py::object exc = make(mt::code_name(e.code()), mt::is_input_error(e.code()), e.what());
      PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(exc.ptr())), exc.ptr());
    }
  });
  g_main_thread = std::this_thread::get_id();
  mt::set_cancel_hook(&python_interrupt_pending);
  mt_bind::bind_all(m);
}
