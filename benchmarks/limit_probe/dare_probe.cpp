// The limit probe of issue 14: a bare Eigen doubling loop (SDA, the loop of
// cpp/src/riccati/dare.cpp without validation, breakdown checks, verification, refinement,
// stability certificate or condition estimate), as a Python module so that bench_dare.py
// times it beside mt.dare through the same kind of call. Whatever mt.dare spends beyond
// this is the price of its checks; build it with the core's flags to compare like with like
// (build.sh; EXTRA_FLAGS="-mavx2 -mfma" for the instruction-set variant).
#include <Eigen/Dense>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

namespace {

using Mat = Eigen::MatrixXd;

// X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q by doubling from G = B R^-1 B', H = Q;
// stops when ||H_{k+1} - H_k||_F <= tol ||H_{k+1}||_F (mt.dare's default criterion).
Mat doubling(Mat A, const Mat& B, const Mat& Q, const Mat& R, double tol, int max_iter) {
  const long n = A.rows();
  Mat G = B * R.partialPivLu().solve(B.transpose());
  Mat H = Q, W(n, n), rhs(n, 2 * n), sol(n, 2 * n), t(n, n), Hold(n, n);
  Eigen::PartialPivLU<Mat> lu(n);
  for (int k = 0; k < max_iter; ++k) {
    W.noalias() = G * H;
    W.diagonal().array() += 1.0;
    lu.compute(W);
    rhs << A, G;
    sol = lu.solve(rhs);
    Hold = H;
    t.noalias() = H * sol.leftCols(n);
    H.noalias() += A.transpose() * t;
    t.noalias() = A * sol.rightCols(n);
    G.noalias() += t * A.transpose();
    t.noalias() = A * sol.leftCols(n);
    A.swap(t);
    if ((H - Hold).norm() <= tol * H.norm()) break;
  }
  return H;
}

}  // namespace

PYBIND11_MODULE(_dare_probe, m) {
  m.doc() = "bare Eigen doubling loop (the limit probe of benchmarks/bench_dare.py)";
  m.def("doubling", &doubling, pybind11::arg("A"), pybind11::arg("B"), pybind11::arg("Q"),
        pybind11::arg("R"), pybind11::arg("tol") = 1e-13, pybind11::arg("max_iter") = 60,
        pybind11::call_guard<pybind11::gil_scoped_release>());
  m.def("flags", [] { return std::string(MT_PROBE_FLAGS); }, "compiler flags of this build");
}
