// Analysis bindings: the H-infinity norm and frequency responses. No logic: conversions
// and the GIL only.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "minimax_track/analysis/hinf_norm.hpp"
#include "registry.hpp"

namespace py = pybind11;
using mt::Mat;
using release = py::call_guard<py::gil_scoped_release>;

static mt_bind::Register register_analysis([](py::module_& m) {
  py::class_<mt::HinfOptions>(m, "HinfOptions")
      .def(py::init<>())
      .def_readwrite("rtol", &mt::HinfOptions::rtol)
      .def_readwrite("max_iter", &mt::HinfOptions::max_iter)
      .def_readwrite("rank_tol", &mt::HinfOptions::rank_tol)
      .def_readwrite("riccati_test", &mt::HinfOptions::riccati_test)
      .def_readwrite("state_names", &mt::HinfOptions::state_names);

  py::class_<mt::HinfNorm>(m, "HinfNorm")
      .def_readonly("norm", &mt::HinfNorm::norm)
      .def_readonly("upper", &mt::HinfNorm::upper)
      .def_readonly("peak_frequency", &mt::HinfNorm::peak_frequency)
      .def_readonly("input_direction", &mt::HinfNorm::input_direction)
      .def_readonly("output_direction", &mt::HinfNorm::output_direction)
      .def_readonly("iterations", &mt::HinfNorm::iterations)
      .def_readonly("pencil_solves", &mt::HinfNorm::pencil_solves)
      .def_readonly("verified_by", &mt::HinfNorm::verified_by)
      .def_readonly("sweep_max", &mt::HinfNorm::sweep_max)
      .def_readonly("sweep_points", &mt::HinfNorm::sweep_points)
      .def_readonly("removed_modes", &mt::HinfNorm::removed_modes);

  m.def("hinf_norm", &mt::hinf_norm, py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"),
        py::arg("options"), release());

  m.def("sigma_max_response", &mt::sigma_max_response, py::arg("A"), py::arg("B"), py::arg("C"),
        py::arg("D"), py::arg("w"), release());
});
