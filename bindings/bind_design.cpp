// Design bindings: structs and the design() call. No logic.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "minimax_track/design/design.hpp"
#include "minimax_track/design/finite_horizon.hpp"
#include "registry.hpp"

namespace py = pybind11;
using release = py::call_guard<py::gil_scoped_release>;

static mt_bind::Register register_design([](py::module_& m) {
  py::enum_<mt::FeedbackMethod>(m, "FeedbackMethod")
      .value("lqr", mt::FeedbackMethod::kLqr)
      .value("poles", mt::FeedbackMethod::kPoles)
      .value("given", mt::FeedbackMethod::kGiven);
  py::enum_<mt::EstimatorModel>(m, "EstimatorModel")
      .value("plant", mt::EstimatorModel::kPlant)
      .value("stabilized", mt::EstimatorModel::kStabilized);
  py::enum_<mt::MarginalPolicy>(m, "MarginalPolicy")
      .value("raise_", mt::MarginalPolicy::kRaise)
      .value("allow", mt::MarginalPolicy::kAllow);

  py::class_<mt::Tolerances>(m, "Tolerances")
      .def(py::init<>())
      .def_readwrite("symmetry", &mt::Tolerances::symmetry)
      .def_readwrite("definite", &mt::Tolerances::definite)
      .def_readwrite("rank", &mt::Tolerances::rank)
      .def_readwrite("cond", &mt::Tolerances::cond)
      .def_readwrite("circle", &mt::Tolerances::circle)
      .def_readwrite("backward", &mt::Tolerances::backward)
      .def_readwrite("steady_state", &mt::Tolerances::steady_state);

  py::class_<mt::Weights>(m, "Weights")
      .def(py::init<>())
      .def_readwrite("Ru", &mt::Weights::Ru)
      .def_readwrite("Rd", &mt::Weights::Rd)
      .def_readwrite("Q2", &mt::Weights::Q2)
      .def_readwrite("Qw", &mt::Weights::Qw)
      .def_readwrite("Qv", &mt::Weights::Qv)
      .def_readwrite("Qx", &mt::Weights::Qx);

  py::class_<mt::DesignOptions>(m, "DesignOptions")
      .def(py::init<>())
      .def_readwrite("feedback", &mt::DesignOptions::feedback)
      .def_readwrite("Q1", &mt::DesignOptions::Q1)
      .def_readwrite("R1", &mt::DesignOptions::R1)
      .def_readwrite("poles", &mt::DesignOptions::poles)
      .def_readwrite("K1", &mt::DesignOptions::K1)
      .def_readwrite("estimator", &mt::DesignOptions::estimator)
      .def_readwrite("marginal", &mt::DesignOptions::marginal)
      .def_readwrite("gamma", &mt::DesignOptions::gamma)
      .def_readwrite("gamma_tol", &mt::DesignOptions::gamma_tol)
      .def_readwrite("gamma_max", &mt::DesignOptions::gamma_max)
      .def_readwrite("gamma_min", &mt::DesignOptions::gamma_min)
      .def_readwrite("gamma_margin", &mt::DesignOptions::gamma_margin)
      .def_readwrite("filter_gain_tol", &mt::DesignOptions::filter_gain_tol)
      .def_readwrite("tol", &mt::DesignOptions::tol)
      .def_readwrite("dare", &mt::DesignOptions::dare);

  py::class_<mt::GammaTrial>(m, "GammaTrial")
      .def_readonly("gamma", &mt::GammaTrial::gamma)
      .def_readonly("feasible", &mt::GammaTrial::feasible)
      .def_property_readonly("failed", [](const mt::GammaTrial& t) { return mt::to_string(t.failed); })
      .def_readonly("value", &mt::GammaTrial::value)
      .def_readonly("detail", &mt::GammaTrial::detail);

  py::enum_<mt::Severity>(m, "Severity")
      .value("error", mt::Severity::kError)
      .value("warning", mt::Severity::kWarning)
      .value("note", mt::Severity::kNote);

  py::class_<mt::Check>(m, "Check")
      .def_property_readonly("name", [](const mt::Check& c) { return mt::to_string(c.name); })
      .def_readonly("value", &mt::Check::value)
      .def_readonly("limit", &mt::Check::limit)
      .def_readonly("ok", &mt::Check::ok)
      .def_readonly("description", &mt::Check::description)
      .def_readonly("severity", &mt::Check::severity)
      .def_readonly("advice", &mt::Check::advice);

  py::class_<mt::Design>(m, "Design")
#define MT_RO(name) .def_readonly(#name, &mt::Design::name)
      MT_RO(gamma) MT_RO(smallest_gamma) MT_RO(K1) MT_RO(phi) MT_RO(L) MT_RO(Lp) MT_RO(Pf) MT_RO(filter_limiting)
      MT_RO(marginal_modes) MT_RO(Bplus) MT_RO(M3) MT_RO(F) MT_RO(Fplus) MT_RO(Bd) MT_RO(Q)
      MT_RO(Hr) MT_RO(M) MT_RO(P) MT_RO(M2) MT_RO(T) MT_RO(S1) MT_RO(S2) MT_RO(Kx2) MT_RO(KS1)
      MT_RO(KS2) MT_RO(Kx) MT_RO(Kr) MT_RO(Kd) MT_RO(gamma_log) MT_RO(report)
      MT_RO(augmented_names);
#undef MT_RO

  py::class_<mt::FiniteHorizon>(m, "FiniteHorizon")
      .def_readonly("P", &mt::FiniteHorizon::P)
      .def_readonly("s", &mt::FiniteHorizon::s)
      .def_readonly("Kx2", &mt::FiniteHorizon::Kx2)
      .def_readonly("feedforward", &mt::FiniteHorizon::feedforward);

  m.def("design", &mt::design, py::arg("plant"), py::arg("weights"), py::arg("options"), release());
  m.def("finite_horizon", &mt::finite_horizon, py::arg("design"), py::arg("B"), py::arg("Ru"),
        py::arg("dr"), release());
}, 50);  // after Plant, before the binders whose functions take a Design
