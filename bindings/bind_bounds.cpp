// l-infinity bound bindings: decay bounds, peak (l1) gains and the split of a system at
// the unit circle. No logic: conversions and the GIL only.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "minimax_track/analysis/circle_split.hpp"
#include "minimax_track/analysis/peak_gain.hpp"
#include "registry.hpp"

namespace py = pybind11;
using release = py::call_guard<py::gil_scoped_release>;

static mt_bind::Register register_bounds([](py::module_& m) {
  py::class_<mt::DecayBound>(m, "DecayBound")
      .def_readonly("K", &mt::DecayBound::K)
      .def_readonly("R", &mt::DecayBound::R)
      .def_readonly("radius", &mt::DecayBound::radius)
      .def_readonly("W", &mt::DecayBound::W);
  m.def("decay_bound", &mt::decay_bound, py::arg("A"), py::arg("R_sigma") = py::none(), release());

  py::class_<mt::PeakGainOptions>(m, "PeakGainOptions")
      .def(py::init<>())
      .def_readwrite("rtol", &mt::PeakGainOptions::rtol)
      .def_readwrite("max_steps", &mt::PeakGainOptions::max_steps)
      .def_readwrite("rank_tol", &mt::PeakGainOptions::rank_tol)
      .def_readwrite("state_names", &mt::PeakGainOptions::state_names)
      .def_readwrite("tol", &mt::PeakGainOptions::tol);
  py::class_<mt::UnboundedChannel>(m, "UnboundedChannel")
      .def_readonly("output", &mt::UnboundedChannel::output)
      .def_readonly("input", &mt::UnboundedChannel::input)
      .def_readonly("modes", &mt::UnboundedChannel::modes);
  py::class_<mt::PeakGain>(m, "PeakGain")
      .def_readonly("lower", &mt::PeakGain::lower)
      .def_readonly("upper", &mt::PeakGain::upper)
      .def_readonly("row_lower", &mt::PeakGain::row_lower)
      .def_readonly("row_upper", &mt::PeakGain::row_upper)
      .def_readonly("steps", &mt::PeakGain::steps)
      .def_readonly("radius", &mt::PeakGain::radius)
      .def_readonly("unbounded", &mt::PeakGain::unbounded);
  m.def("peak_gain", &mt::peak_gain, py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"),
        py::arg("options"), release());

  py::class_<mt::CircleSplit>(m, "CircleSplit")
      .def_readonly("Ts", &mt::CircleSplit::Ts)
      .def_readonly("Bs", &mt::CircleSplit::Bs)
      .def_readonly("Cs", &mt::CircleSplit::Cs)
      .def_readonly("To", &mt::CircleSplit::To)
      .def_readonly("Bo", &mt::CircleSplit::Bo)
      .def_readonly("Co", &mt::CircleSplit::Co)
      .def_readonly("Qo", &mt::CircleSplit::Qo)
      .def_readonly("seen", &mt::CircleSplit::seen);
  m.def("split_at_circle", &mt::split_at_circle, py::arg("A"), py::arg("B"), py::arg("C"),
        py::arg("circle"), py::arg("rtol"), release());
  m.def("describe_seen_modes", &mt::describe_seen_modes, py::arg("split"), py::arg("i"),
        py::arg("j"), py::arg("rtol"), py::arg("names"), release());
});
