// Pole placement binding. No logic: conversions and the GIL only.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "minimax_track/riccati/place.hpp"
#include "registry.hpp"

namespace py = pybind11;
using release = py::call_guard<py::gil_scoped_release>;

static mt_bind::Register register_place([](py::module_& m) {
  py::class_<mt::PlaceOptions>(m, "PlaceOptions")
      .def(py::init<>())
      .def_readwrite("max_sweeps", &mt::PlaceOptions::max_sweeps)
      .def_readwrite("tol", &mt::PlaceOptions::tol)
      .def_readwrite("rank_tol", &mt::PlaceOptions::rank_tol)
      .def_readwrite("verify_factor", &mt::PlaceOptions::verify_factor)
      .def_readwrite("verify_cap", &mt::PlaceOptions::verify_cap);

  py::class_<mt::PlaceResult>(m, "PlaceResult")
      .def_readonly("K", &mt::PlaceResult::K)
      .def_readonly("poles", &mt::PlaceResult::poles)
      .def_readonly("eigenvalues", &mt::PlaceResult::eigenvalues)
      .def_readonly("max_error", &mt::PlaceResult::max_error)
      .def_readonly("tolerance", &mt::PlaceResult::tolerance)
      .def_readonly("condition", &mt::PlaceResult::condition)
      .def_readonly("sweeps", &mt::PlaceResult::sweeps)
      .def_readonly("det_change", &mt::PlaceResult::det_change);

  m.def("solve_place", &mt::solve_place, py::arg("A"), py::arg("B"), py::arg("poles"),
        py::arg("options"), release());
});
