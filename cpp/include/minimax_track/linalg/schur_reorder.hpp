// Reordering a complex Schur form A = U T U^H by unitary swaps of adjacent diagonal entries
// (LAPACK's ztrexc, one rotation per swap). With chosen eigenvalues moved to the trailing
// block T22, a left eigenvector of A for one of them is U [0; y2] with y2 one of T22's:
// eigenvalue problems about a few modes shrink to the size of that block (modes.cpp).
#pragma once

#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace mt {

/// Swaps T(k, k) and T(k + 1, k + 1) of the upper triangular T: T <- G^H T G, U <- U G, with
/// G's first column the eigenvector of the 2 x 2 block for T(k + 1, k + 1). Equal entries
/// are left as they are.
void schur_swap_adjacent(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, long k);

/// Moves the diagonal entries i with selected[i] to the end of T, keeping the order within
/// each group; returns their number k, so that T's trailing k x k block holds them.
long schur_move_to_end(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, std::vector<bool> selected);

/// Moves the diagonal entries i with selected[i] to the front of T, keeping the order within
/// each group; returns their number k, so that U's leading k columns span their invariant
/// subspace.
long schur_move_to_front(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, const std::vector<bool>& selected);

}  // namespace mt
