// The PlantModel base class, bound first (order 0) so that concrete plants
// (linear, quadrotor) can be bound as its subclasses in their own files.
#include <pybind11/eigen.h>

#include "minimax_track/models/plant_model.hpp"
#include "registry.hpp"

namespace py = pybind11;

static mt_bind::Register register_plant_model(
    [](py::module_& m) {
      py::class_<mt::PlantModel, std::shared_ptr<mt::PlantModel>>(m, "PlantModel")
          .def_property_readonly("n", &mt::PlantModel::n)
          .def_property_readonly("m", &mt::PlantModel::m)
          .def_property_readonly("nd", &mt::PlantModel::nd)
          .def_property_readonly("p", &mt::PlantModel::p)
          .def_property_readonly("r", &mt::PlantModel::r)
          .def("step",
               [](const mt::PlantModel& pm, const mt::Vec& x, const mt::Vec& ut, const mt::Vec& dw) {
                 mt::Vec xn(pm.n());
                 pm.step(x, ut, dw, xn);
                 return xn;
               },
               py::arg("x"), py::arg("ut"), py::arg("dw"))
          .def("measure",
               [](const mt::PlantModel& pm, const mt::Vec& x, const mt::Vec& dw) {
                 mt::Vec y(pm.p());
                 pm.measure(x, dw, y);
                 return y;
               },
               py::arg("x"), py::arg("dw"))
          .def("track", [](const mt::PlantModel& pm, const mt::Vec& x) {
            mt::Vec yr(pm.r());
            pm.track(x, yr);
            return yr;
          });
    },
    0);
