// The shifted pencil K − σM of the base-mode problem and its sparse symmetric-indefinite LDLᵀ
// factorisation (docs/formulation.md §2.6, eqs. 2.6a–2.6b): the operator of shift-invert Lanczos and,
// by Sylvester's law of inertia, the count of eigenvalues below σ.
//
// Backend: MUMPS (Debian libmumps-seq-dev), multifrontal LDLᵀ with 2x2 pivots on BLAS-3 fronts, its
// inertia from the pivots (INFOG(12)). CHOLMOD factors indefinite matrices only simplicially (LDLᵀ
// column by column): 16 s against MUMPS's 2 s for the quick rail, > 3 min against 9 s for the paper
// rail (docs/validation.md, "Eigensolver cost").
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>

#include "modal/mumps_group.hpp"

namespace railmodal::modal {

class ShiftedPencil {
 public:
  // The ranks factorising one pencil together with the distributed MUMPS (docs/formulation.md eq. 2.6o;
  // modal/mpi_slicing.cpp): each rank constructs the pencil from the same K and M, keeps its share of the
  // entries (distributed input, ICNTL(18) = 3) and makes the same factorize and solve calls, the destructor
  // included; `x` of a solve is read on the leader only, and M and the inertia count live there.
  using Group = MumpsGroup;
  using Call = MumpsGroup::Call;

  // One symbolic analysis (fill-reducing ordering) of the common pattern of K and M: the pattern of
  // K − σM does not depend on σ. K and M symmetric, of one size.
  ShiftedPencil(const Eigen::SparseMatrix<double>& stiffness, const Eigen::SparseMatrix<double>& mass);
  // The same over the ranks of `group`, every rank calling it (defined in the MPI build only:
  // railmodal_shifted_pencil_mpi).
  ShiftedPencil(const Eigen::SparseMatrix<double>& stiffness, const Eigen::SparseMatrix<double>& mass,
                Group group);
  ~ShiftedPencil();
  ShiftedPencil(const ShiftedPencil&) = delete;
  ShiftedPencil& operator=(const ShiftedPencil&) = delete;

  Eigen::Index size() const;
  double shift() const;

  // LDLᵀ of K − σM, replacing the previous shift's; NumericalError when σ is an eigenvalue to
  // round-off (a singular factor) or the factorisation fails.
  void factorize(double sigma);
  // Eigenvalues below the current shift: the negative eigenvalues of D (eq. 2.6b).
  Eigen::Index negative_pivots() const;
  // x ← (K − σM)⁻¹ x for every column of x (n x k, column-major): one pass over the factor for all k.
  void solve(double* x, Eigen::Index columns);
  // y = M x
  void multiply_mass(const double* x, double* y) const;

  // Cost report: factorisations and right-hand sides solved since construction, and the seconds each took.
  long long factorizations() const;
  long long solves() const;
  double factorization_seconds() const;
  double solve_seconds() const;
  // Entries of the current factor (its memory is 8 bytes each).
  double factor_entries() const;
  // MUMPS's memory for the current factorisation (MB, INFOG(18) and INFOG(19)): on the rank that needs the
  // most, and over all the ranks of the group.
  double factorization_megabytes_per_rank() const;
  double factorization_megabytes_total() const;

 private:
  struct Mumps;
  std::unique_ptr<Mumps> mumps_;
};

}  // namespace railmodal::modal
