// Riccati, LQR and Kalman bindings. No logic: conversions and the GIL only.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "minimax_track/riccati/kalman.hpp"
#include "minimax_track/riccati/lqr.hpp"
#include "registry.hpp"

namespace py = pybind11;
using mt::Mat;
using release = py::call_guard<py::gil_scoped_release>;

static mt_bind::Register register_riccati([](py::module_& m) {
  py::enum_<mt::DareMethod>(m, "DareMethod")
      .value("auto", mt::DareMethod::kAuto)
      .value("doubling", mt::DareMethod::kDoubling)
      .value("schur", mt::DareMethod::kSchur);

  py::class_<mt::DareOptions>(m, "DareOptions")
      .def(py::init<>())
      .def_readwrite("method", &mt::DareOptions::method)
      .def_readwrite("estimate_condition", &mt::DareOptions::estimate_condition)
      .def_readwrite("max_iter", &mt::DareOptions::max_iter)
      .def_readwrite("tol", &mt::DareOptions::tol)
      .def_readwrite("residual_tol", &mt::DareOptions::residual_tol)
      .def_readwrite("breakdown_cond", &mt::DareOptions::breakdown_cond)
      .def_readwrite("require_stabilizing", &mt::DareOptions::require_stabilizing);

  py::class_<mt::DareResult>(m, "DareResult")
      .def_readonly("X", &mt::DareResult::X)
      .def_readonly("iterations", &mt::DareResult::iterations)
      .def_readonly("residual", &mt::DareResult::residual)
      .def_readonly("condition", &mt::DareResult::condition)
      .def_readonly("breakdown_condition", &mt::DareResult::breakdown_condition)
      .def_readonly("closed_loop_radius", &mt::DareResult::closed_loop_radius)
      .def_readonly("stabilizing", &mt::DareResult::stabilizing)
      .def_readonly("method", &mt::DareResult::method)
      .def_readonly("refinement_steps", &mt::DareResult::refinement_steps)
      .def_readonly("fallback_reason", &mt::DareResult::fallback_reason);

  py::class_<mt::LqrResult>(m, "LqrResult")
      .def_readonly("K", &mt::LqrResult::K)
      .def_readonly("S", &mt::LqrResult::S)
      .def_readonly("E", &mt::LqrResult::E)
      .def_readonly("dare", &mt::LqrResult::dare);

  py::class_<mt::KalmanResult>(m, "KalmanResult")
      .def_readonly("L", &mt::KalmanResult::L)
      .def_readonly("Lf", &mt::KalmanResult::Lf)
      .def_readonly("P", &mt::KalmanResult::P)
      .def_readonly("E", &mt::KalmanResult::E)
      .def_readonly("iterations", &mt::KalmanResult::iterations)
      .def_readonly("residual", &mt::KalmanResult::residual)
      .def_readonly("limiting", &mt::KalmanResult::limiting)
      .def_readonly("dare", &mt::KalmanResult::dare);

  py::class_<mt::MarginalMode>(m, "MarginalMode")
      .def_readonly("eigenvalue", &mt::MarginalMode::eigenvalue)
      .def_readonly("kind", &mt::MarginalMode::kind)
      .def_readonly("direction", &mt::MarginalMode::direction);

  m.def("solve_dare", &mt::solve_dare, py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"),
        py::arg("S"), py::arg("options"), release());
  m.def("dare_and_gain", &mt::dare_and_gain, py::arg("A"), py::arg("B"), py::arg("Q"),
        py::arg("R"), py::arg("S"), py::arg("options"), release());
  m.def("riccati_gain", &mt::riccati_gain, py::arg("A"), py::arg("B"), py::arg("R"), py::arg("S"),
        py::arg("X"), release());
  m.def("dlqr", &mt::dlqr, py::arg("A"), py::arg("B"), py::arg("Q"), py::arg("R"), py::arg("N"),
        py::arg("options"), release());
  m.def("dlqe", &mt::dlqe, py::arg("A"), py::arg("G"), py::arg("C"), py::arg("QN"), py::arg("RN"),
        py::arg("options"), release());
}, 0);  // before the design binder, whose options and results name these types
