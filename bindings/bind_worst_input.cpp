// The N-step convolution of a system, its adjoint and the worst finite-length input. No logic.
#include <pybind11/eigen.h>

#include "minimax_track/analysis/lti_response.hpp"
#include "minimax_track/analysis/worst_input.hpp"
#include "registry.hpp"

namespace py = pybind11;
using release = py::call_guard<py::gil_scoped_release>;

static mt_bind::Register register_worst_input([](py::module_& m) {
  m.def("lti_response", &mt::lti_response, py::arg("A"), py::arg("B"), py::arg("C"),
        py::arg("D"), py::arg("u"), release());
  m.def("lti_adjoint_response", &mt::lti_adjoint_response, py::arg("A"), py::arg("B"),
        py::arg("C"), py::arg("D"), py::arg("y"), release());

  py::class_<mt::WorstInputOptions>(m, "WorstInputOptions")
      .def(py::init<>())
      .def_readwrite("tol", &mt::WorstInputOptions::tol)
      .def_readwrite("max_iter", &mt::WorstInputOptions::max_iter)
      .def_readwrite("max_basis_bytes", &mt::WorstInputOptions::max_basis_bytes);
  py::class_<mt::WorstInput>(m, "WorstInput")
      .def_readonly("input", &mt::WorstInput::input)
      .def_readonly("gain", &mt::WorstInput::gain)
      .def_readonly("steps", &mt::WorstInput::steps)
      .def_readonly("residual", &mt::WorstInput::residual);
  m.def("worst_finite_input", &mt::worst_finite_input, py::arg("A"), py::arg("B"), py::arg("C"),
        py::arg("D"), py::arg("start"), py::arg("options"), release());
});
