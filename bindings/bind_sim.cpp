// Bindings of the runtime controller, the linear plant model, noise, the simulator, Monte
// Carlo and the metrics. Glue only: the long runs release the GIL, results are moved (not
// copied) into numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <utility>
#include <vector>

#include "minimax_track/linalg/error.hpp"
#include "minimax_track/models/linear_plant.hpp"
#include "minimax_track/sim/buffer_pool.hpp"
#include "minimax_track/sim/buffer_pool.hpp"
#include "minimax_track/sim/controller.hpp"
#include "minimax_track/sim/metrics.hpp"
#include "minimax_track/sim/monte_carlo.hpp"
#include "minimax_track/sim/noise.hpp"
#include "minimax_track/sim/simulate.hpp"
#include "registry.hpp"

namespace py = pybind11;
using mt::Mat;
using mt::RowMat;
using mt::Vec;
using RowRef = Eigen::Ref<const RowMat>;

// A rows x cols C-order float64 array in a pooled buffer, returned to the pool when numpy
// frees it.
static py::array_t<double> pooled_array(long rows, long cols, double** data) {
  const std::size_t count = std::size_t(rows) * std::size_t(cols);
  double* p = mt::BufferPool::instance().acquire(count);
  py::capsule owner(new std::pair<double*, std::size_t>(p, count), [](void* h) {
    auto* b = static_cast<std::pair<double*, std::size_t>*>(h);
    mt::BufferPool::instance().release(b->first, b->second);
    delete b;
  });
  *data = p;
  return py::array_t<double>({rows, cols}, p, owner);
}

namespace {

mt::Series view(const RowRef& a) { return mt::Series(a.data(), a.rows(), a.cols()); }

mt::SimInputs inputs(const RowRef& r, const RowRef& d, const RowRef& w, const RowRef& v,
                     const mt::Noise& w_noise, const mt::Noise& v_noise,
                     const mt::EarthFrame& d_frame, const Vec& x0, const Vec& z0, long preview) {
  mt::SimInputs in;
  in.r = view(r);
  in.preview = preview;
  in.d = view(d);
  in.w = view(w);
  in.v = view(v);
  in.w_noise = w_noise;
  in.v_noise = v_noise;
  in.d_frame = d_frame;
  in.x0 = x0;
  in.z0 = z0;
  return in;
}

mt::Window window(std::pair<long, long> w) { return mt::Window{w.first, w.second}; }

}  // namespace

static mt_bind::Register register_sim([](py::module_& m) {
  py::class_<mt::ControllerGains>(m, "ControllerGains")
      .def(py::init<>())
      .def_readwrite("n", &mt::ControllerGains::n)
      .def_readwrite("nd", &mt::ControllerGains::nd)
      .def_readwrite("Aa", &mt::ControllerGains::Aa)
      .def_readwrite("Ba", &mt::ControllerGains::Ba)
      .def_readwrite("Ca", &mt::ControllerGains::Ca)
      .def_readwrite("L", &mt::ControllerGains::L)
      .def_readwrite("Kx", &mt::ControllerGains::Kx)
      .def_readwrite("KS2", &mt::ControllerGains::KS2)
      .def_readwrite("Kr", &mt::ControllerGains::Kr)
      .def_readwrite("Kd", &mt::ControllerGains::Kd)
      .def_readwrite("Kp", &mt::ControllerGains::Kp)
      .def_readwrite("Ka", &mt::ControllerGains::Ka)
      .def_readwrite("Kb", &mt::ControllerGains::Kb)
      .def_property_readonly("preview", &mt::ControllerGains::preview)
      .def("validate", &mt::ControllerGains::validate);

  m.def("make_controller_gains", &mt::make_controller_gains, py::arg("plant"), py::arg("Kx"),
        py::arg("KS2"), py::arg("Kr"), py::arg("Kd"), py::arg("L"), py::arg("Kp") = Mat(),
        py::arg("Ka") = Mat(), py::arg("Kb") = Mat());
  m.def("preview_window_gains", &mt::preview_window_gains, py::arg("gains"));

  py::class_<mt::Controller>(m, "Controller")
      .def(py::init<mt::ControllerGains>(), py::arg("gains"))
      .def_property_readonly("gains", &mt::Controller::gains)
      .def("reset", py::overload_cast<>(&mt::Controller::reset))
      .def("reset", py::overload_cast<const Vec&>(&mt::Controller::reset), py::arg("zp"))
      .def_property("state", [](const mt::Controller& c) { return Vec(c.state()); },
                    &mt::Controller::set_state)
      .def_property_readonly("estimate", [](const mt::Controller& c) { return Vec(c.estimate()); })
      .def("step",
           [](mt::Controller& c, const Vec& y, const Vec& r, const Vec& r_next) {
             Vec ut(c.gains().m());
             c.step(y, r, r_next, ut);
             return ut;
           },
           py::arg("y"), py::arg("r"), py::arg("r_next"))
      .def_property_readonly("preview", &mt::Controller::preview)
      .def_property_readonly("window",
                             [](const mt::Controller& c) {
                               const long rows = c.preview() ? c.preview() + 1 : 0;
                               return RowMat(Eigen::Map<const RowMat>(c.window(), rows, c.gains().r()));
                             })
      .def("prime",
           [](mt::Controller& c, const RowRef& refs) { c.prime(refs.data(), refs.rows(), refs.cols()); },
           py::arg("refs"))
      .def("step_window",
           [](mt::Controller& c, const Vec& y, const RowRef& window) {
             Vec ut(c.gains().m());
             c.step_window(y, window.data(), window.rows(), window.cols(), ut);
             return ut;
           },
           py::arg("y"), py::arg("window"))
      .def("step_ahead",
           [](mt::Controller& c, const Vec& y, const Vec& r_newest) {
             Vec ut(c.gains().m());
             c.step_ahead(y, r_newest, ut);
             return ut;
           },
           py::arg("y"), py::arg("r_newest"));

  py::class_<mt::LinearPlant, mt::PlantModel, std::shared_ptr<mt::LinearPlant>>(m, "LinearPlant")
      .def(py::init<mt::Plant>(), py::arg("plant"))
      .def_property_readonly("plant", &mt::LinearPlant::plant);

  py::enum_<mt::Noise::Kind>(m, "NoiseKind")
      .value("none", mt::Noise::Kind::kNone)
      .value("gaussian", mt::Noise::Kind::kGaussian)
      .value("uniform", mt::Noise::Kind::kUniform);
  py::class_<mt::Noise>(m, "Noise")
      .def(py::init<>())
      .def_static("gaussian", &mt::Noise::gaussian, py::arg("covariance"))
      .def_static("uniform", &mt::Noise::uniform, py::arg("bound"))
      .def_readonly("kind", &mt::Noise::kind)
      .def_readonly("dim", &mt::Noise::dim)
      .def_readonly("factor", &mt::Noise::factor)
      .def_readonly("bound", &mt::Noise::bound);

  m.def("noise_samples",
        [](const mt::Noise& noise, long rows, std::uint64_t seed, std::uint64_t stream) {
          return noise.samples(rows, seed, stream);
        },
        py::arg("noise"), py::arg("rows"), py::arg("seed"), py::arg("stream"));
  m.def("realisation_seed", &mt::realisation_seed, py::arg("seed"), py::arg("i"));
  m.def("monte_carlo_lanes", &mt::monte_carlo_lanes, py::arg("realisations"), py::arg("threads"),
        "How many realisations monte_carlo steps in lockstep by default (lanes=0).");

  py::class_<mt::EarthFrame>(m, "EarthFrame")
      .def(py::init<>())
      .def_readwrite("enabled", &mt::EarthFrame::enabled)
      .def_readwrite("psi", &mt::EarthFrame::psi)
      .def_readwrite("theta", &mt::EarthFrame::theta)
      .def_readwrite("phi", &mt::EarthFrame::phi)
      .def_readwrite("offset", &mt::EarthFrame::offset)
      .def("rotate", [](const mt::EarthFrame& f, const Vec& x, const Vec& d_earth) {
        f.validate(x.size(), d_earth.size());
        Vec out(d_earth.size());
        f.rotate(x.data(), d_earth.data(), out.data(), d_earth.size());
        return out;
      }, py::arg("x"), py::arg("d_earth"));

  m.def("simulate_into",
        [](const mt::Plant& plant, const mt::ControllerGains& gains, const RowRef& r,
           const RowRef& d, const RowRef& w, const RowRef& v, const mt::Noise& w_noise,
           const mt::Noise& v_noise, const mt::EarthFrame& d_frame, const Vec& x0,
           const Vec& z0, long preview, std::uint64_t seed, const mt::PlantModel* model,
           Eigen::Ref<RowMat> x, Eigen::Ref<RowMat> z, Eigen::Ref<RowMat> u,
           Eigen::Ref<RowMat> yr, Eigen::Ref<RowMat> e) {
          mt::SimInputs in = inputs(r, d, w, v, w_noise, v_noise, d_frame, x0, z0, preview);
          py::gil_scoped_release release;
          mt::simulate_into(plant, gains, in, seed, model, x, z, u, yr, e);
        },
        py::arg("plant"), py::arg("gains"), py::arg("r"), py::arg("d"), py::arg("w"),
        py::arg("v"), py::arg("w_noise"), py::arg("v_noise"), py::arg("d_frame"),
        py::arg("x0"), py::arg("z0"), py::arg("preview"), py::arg("seed"),
        py::arg("model").none(true),
        py::arg("x").noconvert(), py::arg("z").noconvert(), py::arg("u").noconvert(),
        py::arg("yr").noconvert(), py::arg("e").noconvert());

  m.def("simulate",
        [](const mt::Plant& plant, const mt::ControllerGains& gains, const RowRef& r,
           const RowRef& d, const RowRef& w, const RowRef& v, const mt::Noise& w_noise,
           const mt::Noise& v_noise, const mt::EarthFrame& d_frame, const Vec& x0,
           const Vec& z0, long preview, std::uint64_t seed, const mt::PlantModel* model,
           bool record_signals) {
          mt::SimInputs in = inputs(r, d, w, v, w_noise, v_noise, d_frame, x0, z0, preview);
          py::dict out;
          if (!record_signals && in.N() >= 0) {
            // Trajectories in pooled buffers (buffer_pool.hpp), owned by the numpy arrays.
            const long N = in.N(), nx = model ? model->n() : plant.n();
            const long rows[5] = {N + 1, N, N, N + 1, N + 1};
            const long cols[5] = {nx, gains.na(), gains.m(), gains.r(), gains.r()};
            const char* names[5] = {"x", "z", "u", "yr", "e"};
            double* data[5];
            for (int i = 0; i < 5; ++i) out[names[i]] = pooled_array(rows[i], cols[i], &data[i]);
            using Map = Eigen::Map<RowMat>;
            py::gil_scoped_release release;
            mt::simulate_into(plant, gains, in, seed, model, Map(data[0], rows[0], cols[0]),
                              Map(data[1], rows[1], cols[1]), Map(data[2], rows[2], cols[2]),
                              Map(data[3], rows[3], cols[3]), Map(data[4], rows[4], cols[4]));
            return out;
          }
          mt::SimResult res;
          {
            py::gil_scoped_release release;
            res = mt::simulate(plant, gains, in, seed, model, record_signals);
          }
          out["x"] = py::cast(std::move(res.x));
          out["z"] = py::cast(std::move(res.z));
          out["u"] = py::cast(std::move(res.u));
          out["yr"] = py::cast(std::move(res.yr));
          out["e"] = py::cast(std::move(res.e));
          if (record_signals) {
            out["y"] = py::cast(std::move(res.y));
            out["d"] = py::cast(std::move(res.d));
            out["w"] = py::cast(std::move(res.w));
            out["v"] = py::cast(std::move(res.v));
          }
          return out;
        },
        py::arg("plant"), py::arg("gains"), py::arg("r"), py::arg("d"), py::arg("w"),
        py::arg("v"), py::arg("w_noise"), py::arg("v_noise"), py::arg("d_frame"),
        py::arg("x0"), py::arg("z0"), py::arg("preview"), py::arg("seed"),
        py::arg("model").none(true),
        py::arg("record_signals"));

  m.def("monte_carlo",
        [](const mt::Plant& plant, const std::vector<mt::ControllerGains>& designs,
           const RowRef& r, const RowRef& d, const RowRef& w, const RowRef& v,
           const mt::Noise& w_noise, const mt::Noise& v_noise, const mt::EarthFrame& d_frame,
           const Vec& x0, const Vec& z0, long preview, long realisations, std::uint64_t seed,
           int threads, int lanes,
           bool trajectories, std::pair<long, long> win, std::pair<long, long> steady,
           const mt::PlantModel* model) {
          mt::SimInputs in = inputs(r, d, w, v, w_noise, v_noise, d_frame, x0, z0, preview);
          mt::MonteCarloOptions opt;
          opt.realisations = realisations;
          opt.seed = seed;
          opt.threads = threads;
          opt.lanes = lanes;
          opt.trajectories = trajectories;
          opt.window = window(win);
          opt.steady = window(steady);
          mt::MonteCarloResult res;
          {
            py::gil_scoped_release release;
            res = mt::monte_carlo(plant, designs, in, opt, model);
          }
          py::dict out;
          out["rms"] = py::cast(std::move(res.rms));
          out["max"] = py::cast(std::move(res.max_abs));
          out["steady_state"] = py::cast(std::move(res.steady_state));
          if (trajectories) {
            out["x"] = py::cast(std::move(res.x));
            out["z"] = py::cast(std::move(res.z));
            out["u"] = py::cast(std::move(res.u));
            out["yr"] = py::cast(std::move(res.yr));
            out["e"] = py::cast(std::move(res.e));
          }
          return out;
        },
        py::arg("plant"), py::arg("designs"), py::arg("r"), py::arg("d"), py::arg("w"),
        py::arg("v"), py::arg("w_noise"), py::arg("v_noise"), py::arg("d_frame"),
        py::arg("x0"), py::arg("z0"), py::arg("preview"), py::arg("realisations"),
        py::arg("seed"),
        py::arg("threads"), py::arg("lanes"), py::arg("trajectories"), py::arg("window"),
        py::arg("steady"), py::arg("model").none(true));

  m.def("tracking_metrics",
        [](const Mat& e, std::pair<long, long> win, std::pair<long, long> steady) {
          mt::TrackingMetrics t = mt::tracking_metrics(e, window(win), window(steady));
          return py::make_tuple(t.rms, t.max_abs, t.steady_state);
        },
        py::arg("e"), py::arg("window"), py::arg("steady"));
});
