// Benchmark of the spectrum-slicing eigensolver (docs/formulation.md §2.6) on a
// large sparse pencil with a closed-form spectrum: trilinear (Q1) finite
// elements of the Laplacian on the unit cube, N³ interior nodes, Dirichlet
// boundary, K = L⊗M₁⊗M₁ + M₁⊗L⊗M₁ + M₁⊗M₁⊗L, M = M₁⊗M₁⊗M₁ (27-point stencils, like
// a 3D solid), with 1D L = tridiag(−1, 2, −1), M₁ = tridiag(1, 4, 1)/6, whose
// eigenvalues are λ = μ_i + μ_j + μ_k, μ_i = 6(1 − cos θ_i)/(2 + cos θ_i),
// θ_i = iπ/(N + 1): many exactly repeated eigenvalues (cube symmetry).
//
// Sample run (not a test: about a minute):
//   slicing_benchmark            # N = 37: 50653 DOFs, 300 modes, 100 per slice
//   slicing_benchmark 37 300 100
#include <unsupported/Eigen/KroneckerProduct>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "modal/slicing_eigensolver.hpp"
#include "tests/modal/tridiagonal.hpp"

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

using railmodal::testing::tridiagonal;

// Peak resident set size (kB) from /proc/self/status.
long peak_rss_kb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::stoi(argv[1]) : 37;
  const Eigen::Index modes = argc > 2 ? std::stol(argv[2]) : 300;
  const Eigen::Index per_slice = argc > 3 ? std::stol(argv[3]) : 100;

  // 1. The Q1 pencil and its exact spectrum.
  const SparseMatrix l = tridiagonal(n, -1.0, 2.0), m1 = tridiagonal(n, 1.0 / 6, 4.0 / 6);
  const SparseMatrix lmm = Eigen::kroneckerProduct(l, Eigen::kroneckerProduct(m1, m1)).eval();
  const SparseMatrix mlm = Eigen::kroneckerProduct(m1, Eigen::kroneckerProduct(l, m1)).eval();
  const SparseMatrix mml = Eigen::kroneckerProduct(m1, Eigen::kroneckerProduct(m1, l)).eval();
  const SparseMatrix stiffness = lmm + mlm + mml;
  const SparseMatrix mass = Eigen::kroneckerProduct(m1, Eigen::kroneckerProduct(m1, m1)).eval();
  std::vector<double> mu(n), exact;
  for (int i = 0; i < n; ++i) {
    const double c = std::cos((i + 1) * std::numbers::pi / (n + 1));
    mu[i] = 6 * (1 - c) / (2 + c);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) exact.push_back(mu[i] + mu[j] + mu[k]);
  std::sort(exact.begin(), exact.end());
  std::printf("pencil: %ld DOFs, nnz(K) = %ld, %ld modes, %ld per slice\n",
              static_cast<long>(stiffness.rows()), static_cast<long>(stiffness.nonZeros()),
              static_cast<long>(modes), static_cast<long>(per_slice));

  // 2. Solve.
  const auto start = std::chrono::steady_clock::now();
  railmodal::modal::ModeSelection selection;
  selection.count = modes;
  const railmodal::modal::EigenPairs pairs =
      railmodal::modal::SlicingEigensolver({.modes_per_slice = per_slice})
          .lowest_modes(stiffness, mass, selection);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // 3. Accuracy against the closed form and independently of the solver.
  double worst = 0.0;
  for (Eigen::Index r = 0; r < modes; ++r) {
    worst = std::max(worst, std::abs(pairs.omega(r) * pairs.omega(r) / exact[r] - 1.0));
  }
  const railmodal::modal::ModeQuality quality = railmodal::modal::mode_quality(stiffness, mass, pairs);
  std::printf("wall time %.1f s, peak RSS %.0f MiB\n", seconds, peak_rss_kb() / 1024.0);
  std::printf("max |lambda/exact - 1| = %.2e, max backward error %.2e, M-orthonormality error %.2e\n", worst,
              quality.max_backward_error, quality.orthonormality_error);
  return worst < 1e-10 && quality.max_backward_error < 1e-10 && quality.orthonormality_error < 1e-10 ? 0 : 1;
}
