// Sparse shift-invert Lanczos eigensolver with spectrum slicing for the base
// modes (K + Kw) φ = ω² M φ of large 3D meshes (docs/formulation.md §2.6,
// eqs. 2.6a–2.6g): ARPACK (mode 3) or block Lanczos on slices of the spectrum, one sparse
// LDLᵀ of K − σM per shift reused for all its solves, and the Sturm-sequence
// (inertia) count of K − σM at every slice boundary proving that no mode was missed.
#pragma once

#include "modal/block_lanczos.hpp"
#include "modal/eigensolver.hpp"

namespace railmodal::modal {

struct SlicingOptions {
  // The Lanczos of a run: ARPACK, one solve per step (eq. 2.6c), or blocks of `block_size` solves in
  // one pass over the factor (modal/block_lanczos.hpp, eq. 2.6g).
  enum class Lanczos { arpack, block };
  // nev of a run: the modes per slice (Krylov basis 2 nev + 20, or 2 nev + 2 block_size). 200: the paper
  // rail's 2000 modes in 4 min 22 s against 5 min 25 s at 100 (fewer factorisations and solves per mode;
  // 300: 4 min 00 s, but 3x as many modes above 100 round-off floors; docs/validation.md, "Session 13").
  Eigen::Index modes_per_slice = 200;
  // Block: its sweep is 1.5-1.7x faster than ARPACK's on the paper rail, with relative residuals at the
  // same round-off floors (start block in the range of OP, purified Ritz vectors: docs/formulation.md
  // eqs. 2.6g-2.6h; docs/validation.md, "Eigensolver cost").
  Lanczos lanczos = Lanczos::block;
  Eigen::Index block_size = BlockLanczosOptions{}.block_size;
  // Test hook: in this slice (0-based) drop the highest mode found on every
  // attempt, so the inertia check must fail (-1: off).
  int sabotage_slice = -1;
};

class SlicingEigensolver final : public SymmetricEigensolver {
 public:
  explicit SlicingEigensolver(SlicingOptions options = {});
  // Lowest modes, M-orthonormal and ascending; NumericalError naming the slice
  // when the modes found in a slice differ from its inertia count (eq. 2.6d).
  EigenPairs lowest_modes(const Eigen::SparseMatrix<double>& stiffness,
                          const Eigen::SparseMatrix<double>& mass,
                          const ModeSelection& selection) const override;

 private:
  SlicingOptions options_;
};

// InputError unless K and M are square, of one size and symmetric and the selection asks for at most n − 1
// modes (shift-invert finds at most n − 1 pairs).
void require_sliceable(const Eigen::SparseMatrix<double>& stiffness, const Eigen::SparseMatrix<double>& mass,
                       const ModeSelection& selection);

class ShiftedPencil;

// The modes of one slice (lower, upper] of the pencil (K, M) whose inertia counts at both ends are known
// (eq. 2.6b), independent of the other slices (modal/mpi_slicing.hpp): one run at the middle of the slice
// (the first slice's at its lower end σ₀ < 0, eq. 2.6e), its nev grown until the nearest set covers the
// slice (eq. 2.6c), the modes inside it checked against count_upper − count_lower (eq. 2.6d) and the run
// repeated once with twice the nev; a second mismatch is a NumericalError naming the slice. Ascending λ,
// not M-orthonormalised against other slices (eq. 2.6f). `lambda_scale` = ‖K‖₁/‖M‖₁: the scale of the
// zero-frequency modes (eq. 2.7d) in the first slice.
Pairs slice_modes(ShiftedPencil& pencil, const Eigen::SparseMatrix<double>& mass, double lower,
                  Eigen::Index count_lower, double upper, Eigen::Index count_upper, double lambda_scale,
                  const SlicingOptions& options);

// Number of eigenvalues λ < σ of K φ = λ M φ (M SPD): the negative pivots of
// the LDLᵀ of K − σM (Sylvester's law of inertia, eq. 2.6b). NumericalError
// when σ is (numerically) an eigenvalue.
Eigen::Index count_eigenvalues_below(const Eigen::SparseMatrix<double>& stiffness,
                                     const Eigen::SparseMatrix<double>& mass, double sigma);

}  // namespace railmodal::modal
