// Base modes (K + Kw) φ = ω² M φ (docs/formulation.md §2, eq. 2.6) behind a
// small interface, so that a shift-invert Lanczos backend (ARPACK, spectrum
// slicing) for large 3D meshes can replace the dense solver without touching
// the callers.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <vector>

namespace railmodal::modal {

// The frequency f = ω/2π (Hz) of an eigenvalue λ = ω² of the pencil (K, M), 0 for λ ≤ 0 (a zero-frequency
// mode's round-off).
inline double eigenvalue_hz(double lambda) {
  return std::sqrt(std::max(lambda, 0.0)) / (2.0 * std::numbers::pi);
}

// Which modes to compute: the lowest `count`, or all up to `max_frequency_hz`
// (exactly one of the two).
struct ModeSelection {
  std::optional<Eigen::Index> count;
  std::optional<double> max_frequency_hz;
  // The inertia count at max_frequency_hz when the caller has it (the mirror split's limit search): the
  // slicing solver then needs no factorisation of its own there.
  std::optional<Eigen::Index> count_below_max_frequency = std::nullopt;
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

// Aᵀ = A or Aᵀ = −A to round-off (1e-12 ‖A‖₁, the threshold of require_symmetric), or neither.
enum class Symmetry { general, symmetric, skew };
Symmetry symmetry_of(const Eigen::SparseMatrix<double>& a);
// The largest column sums of |A|, |A − Aᵀ| and |A + Aᵀ| over the columns [first, first + count) of A (all of
// them: the three 1-norms), and the symmetry they show: a rank's columns (modal/mpi_row_blocks.hpp) give the
// whole matrix's as the largest over the ranks.
std::array<double, 3> symmetry_norms(const Eigen::SparseMatrix<double>& a, Eigen::Index first,
                                     Eigen::Index count);
Symmetry symmetry_of(const std::array<double, 3>& norms);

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

// A sum over the DOFs taken on some of them, weighted: Σ_k weights_k x(dofs_k) y(dofs_k).
struct DofQuadrature {
  std::vector<Eigen::Index> dofs;
  std::vector<double> weights;
};

// Φ_Jᵀ A Φ_J for the columns J = `modes` of Φ (all when empty), the sum over the DOFs by `quadrature` (all
// DOFs, weight 1, when empty): the projection on one mirror class by its representative DOFs (eq. 2.7e).
Eigen::MatrixXd project_sparse(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& phi,
                               const std::vector<Eigen::Index>& modes, const DofQuadrature& quadrature);
// Φ_Jᵀ A Φ_J of a set of modes Φ (project_sparse's other arguments): on one process project_sparse with Φ,
// over MPI the sums of each rank's rows added up (modal/mpi_row_blocks.hpp).
using SparseProjection =
    std::function<Eigen::MatrixXd(const Eigen::SparseMatrix<double>& a,
                                  const std::vector<Eigen::Index>& modes, const DofQuadrature& quadrature)>;

// The same with A's symmetry given: `a` the principal submatrix of the whole A on a rank's rows and their
// neighbours (modal/mpi_row_blocks.hpp), whose partial sum over its rows has the whole matrix's symmetry
// only once summed over the ranks.
Eigen::MatrixXd project_sparse(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& phi,
                               const std::vector<Eigen::Index>& modes, const DofQuadrature& quadrature,
                               Symmetry symmetry);

// Accuracy of computed modes, measured independently of the solver (eq. 2.7a): per mode the backward error
// η = ‖K φ − ω² M φ‖ / ((‖K‖ + ω² ‖M‖) ‖φ‖) (1-norms of the matrices, 2-norms of the vectors), the
// relative residual ρ = ‖K φ − ω² M φ‖ / ‖K φ‖ and its round-off floor ε ‖|K| |φ|‖ / ‖K φ‖ (what an
// exact eigenvector evaluated in double precision gives: ρ of the low modes, λ ≪ ‖K‖/‖M‖, cannot be
// smaller); and max |ΦᵀMΦ − I|. For a zero-frequency mode, where ρ is 0/0 (K φ and ω² M φ both round-off),
// the null-vector backward error β = ‖K φ‖ / (‖K‖ ‖φ‖) (eq. 2.7b) and the rigid-body content c, the share
// of φ's M-norm in the span of the mesh's rigid-body fields (eq. 2.7c), classify it (eq. 2.7d): zero when
// ω² ≤ λ₀ = 1e-10 ‖K‖₁/‖M‖₁ and β ≤ 1e-10, rigid when zero and c ≥ 1 − 1e-6.
struct ModeQuality {
  Eigen::VectorXd backward_error;       // η
  Eigen::VectorXd relative_residual;    // ρ
  Eigen::VectorXd round_off_floor;      // of ρ
  Eigen::VectorXd zero_backward_error;  // β (eq. 2.7b)
  Eigen::VectorXd rigid_content;        // c (eq. 2.7c); NaN without rigid-body fields
  Eigen::VectorXi zero;                 // 1: a zero-frequency mode (eq. 2.7d)
  Eigen::VectorXi rigid;                // 1: a rigid-body mode, zero and c ≈ 1 (eq. 2.7d)
  double zero_eigenvalue_limit = 0.0;   // λ₀ (rad²/s²)
  Eigen::Index rigid_count = 0;
  double max_backward_error = 0.0;
  double max_relative_residual = 0.0;  // of the modes that are not rigid-body modes
  double orthonormality_error = 0.0;
};

// The limits of eq. 2.7d: ω² ≤ kZeroEigenvalue ‖K‖₁/‖M‖₁ and β ≤ kZeroBackwardError make a mode a
// zero-frequency one, 1 − c ≤ kRigidContentDefect a zero mode a rigid-body one (formulation §2.7).
inline constexpr double kZeroEigenvalue = 1e-10;
inline constexpr double kZeroBackwardError = 1e-10;
inline constexpr double kRigidContentDefect = 1e-6;

// M R̂ for an M-orthonormal basis R̂ of the span of the rigid-body fields R (eq. 2.7c): R̂ = R V D^(−1/2)
// from the eigen-decomposition RᵀMR = V D Vᵀ, directions with d ≤ 1e-12 d_max dropped (fields dependent
// on a degenerate mesh). n x 0 without fields.
Eigen::MatrixXd mass_times_rigid_basis(const Eigen::SparseMatrix<double>& mass,
                                       const Eigen::MatrixXd& fields);

// The rows of the model whose terms one process sums in mode_quality's norms and M-inner products: all of
// them (whole_model_rows), or a rank's share over MPI (modal/mpi_row_blocks.hpp), where K, M and Φ are the
// principal submatrices and rows of a rank's rows [begin, begin + count) and their neighbours, and each
// partial sum is summed over the ranks. The norms ‖K‖₁, ‖M‖₁, the symmetries and M R̂ (its rows [begin,
// begin + count)) are the whole model's.
struct QualityRows {
  Eigen::Index begin = 0, count = 0;
  double stiffness_norm = 0.0, mass_norm = 0.0;
  Symmetry stiffness_symmetry = Symmetry::general, mass_symmetry = Symmetry::general;
  Eigen::MatrixXd mass_rigid;
  std::function<void(double* sums, Eigen::Index size)> sum_over_ranks;  // none: one process
};
QualityRows whole_model_rows(const Eigen::SparseMatrix<double>& stiffness,
                             const Eigen::SparseMatrix<double>& mass, const Eigen::MatrixXd& rigid_fields);

// `rigid_fields`: the rigid-body fields of the model's nodes (n x k, rigid_body_fields in fe_model.hpp), or
// none (n x 0: c is NaN and no zero mode can be classified rigid).
ModeQuality mode_quality(const Eigen::SparseMatrix<double>& stiffness,
                         const Eigen::SparseMatrix<double>& mass, const EigenPairs& modes,
                         const Eigen::MatrixXd& rigid_fields = Eigen::MatrixXd());
// The same over the rows `rows` (every process of a job calls it with its own).
ModeQuality mode_quality(const Eigen::SparseMatrix<double>& stiffness,
                         const Eigen::SparseMatrix<double>& mass, const EigenPairs& modes,
                         const QualityRows& rows);

// A solver returns any M-orthonormal basis of the zero-frequency modes (eq. 2.7d); where they are more
// than the rigid-body motions (a free body with a mechanism, two unconnected bodies) its modes mix the two
// kinds and no single one is either. Rotates them, Φ_Z ← Φ_Z U (U orthogonal: ΦᵀMΦ = I and the other modes
// untouched), onto the principal vectors of their span and the rigid-body fields' span (the SVD
// Φ_Zᵀ M R̂ = U S Vᵀ, R̂ M-orthonormal), so that each is a rigid-body motion (c = s² ≈ 1) or M-orthogonal
// to them all (c ≈ 0); their ω from the Rayleigh quotients, ascending. Returns whether it rotated: not when
// every zero mode's c is already within kRigidContentDefect of 0 or 1 (a single free body: the solver's
// shapes are kept).
bool separate_rigid_modes(const Eigen::SparseMatrix<double>& stiffness,
                          const Eigen::SparseMatrix<double>& mass, const Eigen::MatrixXd& rigid_fields,
                          EigenPairs& modes);

// NumericalError naming the worst mode when η or the orthonormality error exceeds 1e-8 (a sound solve
// gives ~n ε), or ρ of a mode that is not a rigid-body mode exceeds both 1e-8 and 100 times its round-off
// floor (eq. 2.7a); InputError naming them when zero-frequency modes are not rigid-body motions (eq. 2.7d:
// a mechanism, a missing connection or constraint, or no rigid-body fields to compare with).
void require_accurate(const ModeQuality& quality);

}  // namespace railmodal::modal
