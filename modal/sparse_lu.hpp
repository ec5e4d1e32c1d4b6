// The LU factorisation of a sparse square matrix, non-symmetric in its values, by MUMPS (SYM = 0, its
// fill-reducing ordering, modal/mumps_instance.hpp): the static stage's K_eq(V) (docs/formulation.md §5,
// eqs. 5.20–5.21). One factorisation serves the solves with the matrix and with its transpose (MUMPS's
// ICNTL(9)). In the MPI build the factorisation can be spread over the ranks of a group (eq. 5.21): the
// matrix and the right-hand sides on the leader, the fronts over the ranks.
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <memory>

#include "modal/mumps_group.hpp"

namespace railmodal::modal {

class SparseLU {
 public:
  // Analysis and factorisation of `matrix` on this process; NumericalError if it is singular to round-off
  // (a null pivot) or MUMPS fails (memory).
  explicit SparseLU(const Eigen::SparseMatrix<double>& matrix);
  // The same over the ranks of `group`, every rank calling it (a group of several ranks in the MPI build
  // only: railmodal_mumps_mpi); `matrix` is read on the leader only (centralised input).
  SparseLU(const Eigen::SparseMatrix<double>& matrix, MumpsGroup group);
  ~SparseLU();
  SparseLU(const SparseLU&) = delete;
  SparseLU& operator=(const SparseLU&) = delete;

  // x ← A⁻¹ x, or A⁻ᵀ x when `transposed`, for every column of x (n x columns, column-major, on the leader;
  // not read elsewhere).
  void solve(double* x, Eigen::Index columns, bool transposed);

  // The factorisation's cost: its seconds (analysis included), the factors' entries (8 bytes each), MUMPS's
  // memory for them (MB, INFOG(18) and INFOG(19)) on the rank that needs the most and over all the ranks.
  struct Cost {
    double seconds = 0.0, entries = 0.0, megabytes_per_rank = 0.0, megabytes_total = 0.0;
  };
  Cost cost() const;

 private:
  struct Mumps;
  std::unique_ptr<Mumps> mumps_;
};

}  // namespace railmodal::modal
