// The game channel of the minimax certificate (ERRATA N4), so that Python builds it from
// the same code as report['l2_gain']. No logic.
#include <pybind11/eigen.h>

#include "minimax_track/design/certificate.hpp"
#include "registry.hpp"

namespace py = pybind11;
using release = py::call_guard<py::gil_scoped_release>;

static mt_bind::Register register_certificate([](py::module_& m) {
  py::class_<mt::GameChannel>(m, "GameChannel")
      .def_readonly("A", &mt::GameChannel::A)
      .def_readonly("B", &mt::GameChannel::B)
      .def_readonly("C", &mt::GameChannel::C);
  m.def("game_channel", &mt::game_channel, py::arg("phi"), py::arg("B"), py::arg("Bd"),
        py::arg("Kx2"), py::arg("Cr"), py::arg("weights"), release());
});
