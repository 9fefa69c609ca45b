// Plant binding: a plain struct.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "minimax_track/models/plant.hpp"
#include "registry.hpp"

namespace py = pybind11;

static mt_bind::Register register_plant([](py::module_& m) {
  py::class_<mt::Plant>(m, "Plant")
      .def(py::init<>())
      .def_readwrite("A", &mt::Plant::A)
      .def_readwrite("B", &mt::Plant::B)
      .def_readwrite("G", &mt::Plant::G)
      .def_readwrite("Cr", &mt::Plant::Cr)
      .def_readwrite("C", &mt::Plant::C)
      .def_readwrite("H", &mt::Plant::H)
      .def_readwrite("V", &mt::Plant::V)
      .def_readwrite("dt", &mt::Plant::dt)
      .def_readwrite("state_names", &mt::Plant::state_names)
      .def("validate", &mt::Plant::validate);
}, 0);  // before every binder whose functions take a Plant (their signatures name it)
