// Block shift-invert Lanczos in the M inner product (docs/formulation.md §2.6, eq. 2.6g): the
// eigenpairs of K φ = λ M φ nearest a shift σ from blocks of b right-hand sides per pass over the
// LDLᵀ factor of K − σM, the alternative to ARPACK's one solve per Lanczos step in the spectrum slicing.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cstdint>
#include <optional>

namespace railmodal::modal {

class ShiftedPencil;

// Eigenpairs (λ, φ), λ ascending, φ M-orthonormal.
struct Pairs {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd vectors;
};

struct BlockLanczosOptions {
  // Right-hand sides per solve (the columns of a block); 8 was the fastest of 4, 8, 16, 32 on the 36k-DOF
  // rail (docs/validation.md, "Eigensolver cost").
  Eigen::Index block_size = 8;
  // A Ritz pair (θ, y) is converged when ‖OP y − θ y‖_M ≤ tolerance |θ| (ARPACK's test); the relative
  // residual of the purified vector is that scaled by M (docs/formulation.md §2.6, eqs. 2.6g-2.6h).
  double tolerance = 1e-12;
  // Thick restarts before giving up; the pairs converged by then are returned.
  int max_restarts = 100;
  // Of the random start block (std::mt19937_64): runs are reproducible.
  std::uint64_t seed = 0x5eed1a9c205ULL;
};

// The `nev` eigenvalues nearest the pencil's shift σ (largest |θ|, θ = 1/(λ − σ), of OP = (K − σM)⁻¹M),
// by block Lanczos with full M-reorthogonalisation and Krylov–Schur thick restarts (eq. 2.6g). Returns
// only the converged pairs: the nev nearest σ when all converge, fewer when the restarts run out.
// `mass` is the pencil's M (its products with whole blocks are done here). With `reach_down_to` (a λ below
// σ), nev grows by half in the same Krylov space, not in a new run, until the nev nearest reach down to it
// (a slice's lower boundary, eq. 2.6c).
Pairs block_nearest_eigenpairs(ShiftedPencil& pencil, const Eigen::SparseMatrix<double>& mass,
                               Eigen::Index nev, const BlockLanczosOptions& options = {},
                               std::optional<double> reach_down_to = std::nullopt);

}  // namespace railmodal::modal
