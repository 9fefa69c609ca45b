// Quadrotor model bindings (Section V). No logic: conversions only.
// QuadrotorPlant derives from the PlantModel base bound in bind_plant_model.cpp (order 0,
// shared_ptr holder), which also provides n, m, nd, p, r, step, measure and track.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <memory>

#include "minimax_track/quadrotor.hpp"
#include "registry.hpp"

namespace py = pybind11;

static mt_bind::Register reg([](py::module_& m) {
  py::class_<mt::QuadrotorParams>(m, "QuadrotorParams")
      .def(py::init<>())
      .def_readwrite("mass", &mt::QuadrotorParams::mass)
      .def_readwrite("g", &mt::QuadrotorParams::g)
      .def_readwrite("Ix", &mt::QuadrotorParams::Ix)
      .def_readwrite("Iy", &mt::QuadrotorParams::Iy)
      .def_readwrite("Iz", &mt::QuadrotorParams::Iz)
      .def_readwrite("arm", &mt::QuadrotorParams::arm)
      .def_readwrite("b", &mt::QuadrotorParams::b)
      .def_readwrite("k", &mt::QuadrotorParams::k)
      .def_readwrite("tau", &mt::QuadrotorParams::tau)
      .def_readwrite("n_min", &mt::QuadrotorParams::n_min)
      .def_readwrite("n_max", &mt::QuadrotorParams::n_max)
      .def_property_readonly("n0", &mt::QuadrotorParams::n0)
      .def("validate", &mt::QuadrotorParams::validate);

  py::class_<mt::QuadrotorJacobian>(m, "QuadrotorJacobian")
      .def_readonly("Ac", &mt::QuadrotorJacobian::Ac)
      .def_readonly("Bc", &mt::QuadrotorJacobian::Bc)
      .def_readonly("Gc", &mt::QuadrotorJacobian::Gc);

  m.def("quadrotor_mix", &mt::quadrotor_mix);
  m.def("quadrotor_derivative", &mt::quadrotor_derivative, py::arg("params"), py::arg("x_abs"),
        py::arg("delta"), py::arg("d_body"));
  m.def("quadrotor_linearize_hover", &mt::quadrotor_linearize_hover, py::arg("params"));
  m.def("quadrotor_jacobian_fd", &mt::quadrotor_jacobian_fd, py::arg("params"),
        py::arg("x_abs"), py::arg("delta"), py::arg("d_body"), py::arg("h_rel") = 1e-6);
  m.def("zoh_discretize", &mt::zoh_discretize, py::arg("Ac"), py::arg("Bc"), py::arg("Ts"));
  m.def("quadrotor_sensor_std", &mt::quadrotor_sensor_std, py::arg("params"));
  m.def("quadrotor_linear_plant", &mt::quadrotor_linear_plant, py::arg("params"),
        py::arg("Ts"));
  m.def("quadrotor_state_names", &mt::quadrotor_state_names);
  m.def("rotation_body_to_earth", &mt::rotation_body_to_earth, py::arg("phi"),
        py::arg("theta"), py::arg("psi"));
  m.def("body_from_earth", &mt::body_from_earth, py::arg("phi"), py::arg("theta"),
        py::arg("psi"), py::arg("d_E"));

  py::class_<mt::QuadrotorPlant, mt::PlantModel, std::shared_ptr<mt::QuadrotorPlant>>(
      m, "QuadrotorPlant")
      .def(py::init<const mt::QuadrotorParams&, double, int>(),
           py::arg("params") = mt::QuadrotorParams(), py::arg("Ts") = 0.0125,
           py::arg("substeps") = 4)
      .def_property_readonly("params", &mt::QuadrotorPlant::params)
      .def_property_readonly("Ts", &mt::QuadrotorPlant::Ts)
      .def_property_readonly("substeps", &mt::QuadrotorPlant::substeps)
      .def_property_readonly("n0", &mt::QuadrotorPlant::n0)
      .def("clone", [](const mt::QuadrotorPlant& pl) {
        return std::shared_ptr<mt::PlantModel>(pl.clone());
      });
});
