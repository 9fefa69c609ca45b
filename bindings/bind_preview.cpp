// Preview bindings: the preview gains of a design and the reach of preview. No logic.
#include <pybind11/eigen.h>

#include "minimax_track/design/preview.hpp"
#include "registry.hpp"

namespace py = pybind11;
using release = py::call_guard<py::gil_scoped_release>;

static mt_bind::Register register_preview([](py::module_& m) {
  py::class_<mt::PreviewGains>(m, "PreviewGains")
      .def_readonly("Np", &mt::PreviewGains::Np)
      .def_readonly("Kp", &mt::PreviewGains::Kp)
      .def_readonly("Ka", &mt::PreviewGains::Ka)
      .def_readonly("Kb", &mt::PreviewGains::Kb)
      .def_readonly("reach", &mt::PreviewGains::reach)
      .def_readonly("ramp_residual", &mt::PreviewGains::ramp_residual);

  m.def("preview_gains",
        [](const mt::Design& D, const mt::Mat& B, const mt::Mat& Ru, long Np) {
          return mt::preview_gains(D, B, Ru, Np);
        },
        py::arg("design"), py::arg("B"), py::arg("Ru"), py::arg("Np"), release());
  m.def("preview_reach", &mt::preview_reach, py::arg("T"), py::arg("rel") = mt::kPreviewReachTol,
        release());
  m.attr("PREVIEW_REACH_TOL") = mt::kPreviewReachTol;
});
