// Base modes (K + Kw) φ = ω² M φ (docs/formulation.md §2, eq. 2.6) behind a
// small interface, so that a shift-invert Lanczos backend (ARPACK, spectrum
// slicing) for large 3D meshes can replace the dense solver without touching
// the callers.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <optional>

namespace railmodal::modal {

// Which modes to compute: the lowest `count`, or all up to `max_frequency_hz`
// (exactly one of the two).
struct ModeSelection {
  std::optional<Eigen::Index> count;
  std::optional<double> max_frequency_hz;
};

// InputError unless exactly one of the two is given, a count lies in [1, max_count] (what the solver can
// return of the model's DOFs) and a maximum frequency is positive.
void validate(const ModeSelection& selection, Eigen::Index max_count, Eigen::Index dof_count);

// M-normalised (ΦᵀMΦ = I), ascending ω.
struct EigenPairs {
  Eigen::VectorXd omega;   // rad/s
  Eigen::MatrixXd shapes;  // n_dofs x m
};

class SymmetricEigensolver {
 public:
  virtual ~SymmetricEigensolver() = default;
  // Lowest modes of K φ = ω² M φ, K symmetric positive semi-definite, M symmetric positive definite.
  virtual EigenPairs lowest_modes(const Eigen::SparseMatrix<double>& stiffness,
                                  const Eigen::SparseMatrix<double>& mass,
                                  const ModeSelection& selection) const = 0;
};

// Dense LAPACK-style solve of the whole pencil: right for up to a few thousand DOFs.
class DenseEigensolver final : public SymmetricEigensolver {
 public:
  static constexpr Eigen::Index kMaxDofs = 4000;  // ~ 4 dense n x n copies: 0.5 GB
  EigenPairs lowest_modes(const Eigen::SparseMatrix<double>& stiffness,
                          const Eigen::SparseMatrix<double>& mass,
                          const ModeSelection& selection) const override;
};

// Shared by the solvers: max column sum |a_ij|, and NumericalError
// "<solver>: the <name> matrix is not symmetric" beyond round-off.
double one_norm(const Eigen::SparseMatrix<double>& a);
void require_symmetric(const Eigen::SparseMatrix<double>& a, const char* solver, const char* name);

// A X for a symmetric sparse A, in one pass over A for all columns of X: X row-major, so that each entry
// of A updates a contiguous row (the column-major product streams A once per column), and A's CSC
// arrays read as CSR (Aᵀ = A) let Eigen's OpenMP product split the rows between threads, no copy of A.
Eigen::MatrixXd symmetric_times(const Eigen::SparseMatrix<double>& a,
                                const Eigen::Ref<const Eigen::MatrixXd>& x);

// Φ ← Φ R⁻¹ with RᵀR = ΦᵀMΦ: one Cholesky–QR over all of Φ in the M inner product (eq. 2.6f), the
// columns in ascending λ, so that mode j changes only by its overlaps with the modes below it and its
// relative residual (eq. 2.7a) grows by at most those overlaps. For modes already M-orthonormal to ≲ 1e-6
// (computed eigenvectors of separate Lanczos runs), one pass leaves them so to round-off (~ε κ(Φ)², κ ≈ 1).
// The Gram matrix in chunks of columns (no second n x m copy), the solve in place. NumericalError when Φ's
// columns are (numerically) dependent.
void m_orthonormalise_ascending(const Eigen::SparseMatrix<double>& mass, Eigen::MatrixXd& phi);

// ΦᵀAΦ for a sparse A without an n x m temporary (eq. 2.7): only the DOFs A touches (the bed matrices
// live on the foot faces), chunks of columns of Φ each multiplied in one pass over A, then one GEMM;
// only the upper triangle when A is symmetric or skew (the lower by ±): half the flops.
Eigen::MatrixXd project_sparse(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& phi);

// Accuracy of computed modes, measured independently of the solver (eq. 2.7a): per mode the backward error
// η = ‖K φ − ω² M φ‖ / ((‖K‖ + ω² ‖M‖) ‖φ‖) (1-norms of the matrices, 2-norms of the vectors), the
// relative residual ρ = ‖K φ − ω² M φ‖ / ‖K φ‖ and its round-off floor ε ‖|K| |φ|‖ / ‖K φ‖ (what an
// exact eigenvector evaluated in double precision gives: ρ of the low modes, λ ≪ ‖K‖/‖M‖, cannot be
// smaller); and max |ΦᵀMΦ − I|.
struct ModeQuality {
  Eigen::VectorXd backward_error;     // η
  Eigen::VectorXd relative_residual;  // ρ
  Eigen::VectorXd round_off_floor;    // of ρ
  double max_backward_error = 0.0;
  double max_relative_residual = 0.0;
  double orthonormality_error = 0.0;
};
ModeQuality mode_quality(const Eigen::SparseMatrix<double>& stiffness,
                         const Eigen::SparseMatrix<double>& mass, const EigenPairs& modes);

// NumericalError naming the worst mode when η or the orthonormality error exceeds 1e-8 (a sound solve
// gives ~n ε), or ρ exceeds both 1e-8 and 100 times its round-off floor (eq. 2.7a).
void require_accurate(const ModeQuality& quality);

}  // namespace railmodal::modal
