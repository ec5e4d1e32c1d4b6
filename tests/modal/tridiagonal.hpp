// Symmetric tridiagonal test matrices tridiag(off, diagonal, off): the 1D stencils of the eigensolver
// tests' Kronecker-product pencils.
#pragma once

#include <Eigen/Sparse>
#include <vector>

namespace railmodal::testing {

inline Eigen::SparseMatrix<double> tridiagonal(int n, double off, double diagonal) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, diagonal);
    if (i + 1 < n) t.emplace_back(i, i + 1, off), t.emplace_back(i + 1, i, off);
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

}  // namespace railmodal::testing
