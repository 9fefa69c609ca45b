// Quadrotor model bindings (Section V). No logic: conversions only.
// QuadrotorPlant derives from the PlantModel base bound in bind_plant_model.cpp (order 0,
// shared_ptr holder), which also provides n, m, nd, p, r, step, measure and track.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <vector>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/models/quadrotor.hpp"
#include "minimax_track/models/rotation.hpp"
#include "registry.hpp"

namespace py = pybind11;

static mt_bind::Register register_quadrotor([](py::module_& m) {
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

  m.def("quadrotor_derivative", &mt::quadrotor_derivative, py::arg("params"), py::arg("x_abs"),
        py::arg("delta"), py::arg("d_body"));
  m.def("quadrotor_linearize_hover", &mt::quadrotor_linearize_hover, py::arg("params"));
  m.def("quadrotor_jacobian_fd", &mt::quadrotor_jacobian_fd, py::arg("params"),
        py::arg("x_abs"), py::arg("delta"), py::arg("d_body"), py::arg("h_rel") = 1e-6);
  m.def("quadrotor_sensor_std", &mt::quadrotor_sensor_std, py::arg("params"));
  m.def("quadrotor_linear_plant", &mt::quadrotor_linear_plant, py::arg("params"),
        py::arg("Ts"));
  // Vectorised: three equal-length 1-D arrays give (N, 3, 3); three scalars give (3, 3).
  m.def("rotation_body_to_earth",
        [](const py::array_t<double, py::array::c_style | py::array::forcecast>& phi,
           const py::array_t<double, py::array::c_style | py::array::forcecast>& theta,
           const py::array_t<double, py::array::c_style | py::array::forcecast>& psi) {
          const bool scalar = phi.ndim() == 0 && theta.ndim() == 0 && psi.ndim() == 0;
          if (!scalar && (phi.ndim() != 1 || theta.ndim() != 1 || psi.ndim() != 1))
            throw mt::Error(mt::ErrorCode::kShape,
                            "rotation_body_to_earth: phi, theta and psi must be three scalars "
                            "or three 1-D arrays");
          using CVec = Eigen::Map<const mt::Vec>;
          const CVec f(phi.data(), phi.size()), t(theta.data(), theta.size()),
              s(psi.data(), psi.size());
          py::array_t<double> out(scalar ? std::vector<py::ssize_t>{3, 3}
                                         : std::vector<py::ssize_t>{phi.size(), 3, 3});
          mt::rotation_body_to_earth(f, t, s, out.mutable_data());
          return out;
        },
        py::arg("phi"), py::arg("theta"), py::arg("psi"));
  m.def("body_from_earth", &mt::body_from_earth, py::arg("phi"), py::arg("theta"),
        py::arg("psi"), py::arg("d_E"));

  py::class_<mt::QuadrotorPlant, mt::PlantModel, std::shared_ptr<mt::QuadrotorPlant>>(
      m, "QuadrotorPlant")
      .def(py::init<const mt::QuadrotorParams&, double, int>(),
           py::arg_v("params", mt::QuadrotorParams(), "QuadrotorParams()"), py::arg("Ts") = 0.0125,
           py::arg("substeps") = 4)
      .def_property_readonly("params", &mt::QuadrotorPlant::params)
      .def_property_readonly("Ts", &mt::QuadrotorPlant::Ts)
      .def_property_readonly("substeps", &mt::QuadrotorPlant::substeps)
      .def_property_readonly("n0", &mt::QuadrotorPlant::n0)
      .def("clone", [](const mt::QuadrotorPlant& pl) {
        return std::shared_ptr<mt::PlantModel>(pl.clone());
      });
});
