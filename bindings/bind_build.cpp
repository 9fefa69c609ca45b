// Bindings of the build description (build_info.hpp) and the run-time BLAS (blas.hpp).
// Glue only.
#include <string>

#include "minimax_track/linalg/blas.hpp"
#include "minimax_track/linalg/build_info.hpp"
#include "registry.hpp"

namespace py = pybind11;

static mt_bind::Register register_build([](py::module_& m) {
  py::class_<mt::BlasInfo>(m, "BlasInfo")
      .def_readonly("loaded", &mt::BlasInfo::loaded)
      .def_readonly("library", &mt::BlasInfo::library)
      .def_readonly("core", &mt::BlasInfo::core)
      .def_readonly("min_size", &mt::BlasInfo::min_size);
  py::class_<mt::BuildInfo>(m, "BuildInfo")
      .def_readonly("compiler", &mt::BuildInfo::compiler)
      .def_readonly("eigen", &mt::BuildInfo::eigen)
      .def_readonly("simd", &mt::BuildInfo::simd)
      .def_readonly("kernels", &mt::BuildInfo::kernels)
      .def_readonly("blas", &mt::BuildInfo::blas);
  m.def("build_info", &mt::build_info);
  m.def("load_blas", &mt::load_blas, py::arg("path"), py::arg("prefix"), py::arg("min_size"));
  m.def("unload_blas", &mt::unload_blas);
});
