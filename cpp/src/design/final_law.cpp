#include "minimax_track/design/final_law.hpp"

#include "minimax_track/linalg/factorizations.hpp"

namespace mt {

void step6_final_law(const Plant& pl, Design& D) {
  const long n = pl.n(), m = pl.m();
  Lu imp(Mat::Identity(n, n) - D.phi);
  const Mat ImP_B = imp.solve(pl.B), ImP_M3G = imp.solve(D.M3 * pl.G);
  D.Kx = D.K1 + D.Kx2;
  D.Kr = (D.Kx2 * ImP_B + Mat::Identity(m, m)) * D.Fplus;
  D.Kd = D.Kx2 * ImP_M3G - D.Kx2 * ImP_B * D.Fplus * pl.Cr * ImP_M3G - D.Fplus * pl.Cr * ImP_M3G -
         D.Bplus * pl.G;
}

}  // namespace mt
