#include "modal/eigensolver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "modal/blas.hpp"

namespace railmodal::modal {

void validate(const ModeSelection& selection, Eigen::Index max_count, Eigen::Index dof_count) {
  if (selection.count.has_value() == selection.max_frequency_hz.has_value()) {
    throw InputError("mode selection: give exactly one of a mode count and a maximum frequency");
  }
  if (selection.count && (*selection.count < 1 || *selection.count > max_count)) {
    throw InputError(log::cat("mode selection: ", *selection.count, " modes requested, at most ", max_count,
                              " of a model of ", dof_count, " DOFs"));
  }
  if (selection.max_frequency_hz && !(*selection.max_frequency_hz > 0.0)) {
    throw InputError("mode selection: the maximum frequency must be positive");
  }
}

double one_norm(const Eigen::SparseMatrix<double>& a) {
  double norm = 0.0;
  for (Eigen::Index j = 0; j < a.outerSize(); ++j) {
    double column = 0.0;
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) column += std::abs(it.value());
    norm = std::max(norm, column);
  }
  return norm;
}

void require_symmetric(const Eigen::SparseMatrix<double>& a, const char* solver, const char* name) {
  const Eigen::SparseMatrix<double> at = a.transpose();
  const double asymmetry = one_norm(a - at);
  // Assembly sums the same element entries in either order: round-off only.
  if (asymmetry > 1e-12 * one_norm(a)) {
    throw NumericalError(log::cat(solver, ": the ", name, " matrix is not symmetric (|A - AT|_1 / |A|_1 = ",
                                  asymmetry / one_norm(a), ")"));
  }
}

using Sparse = Eigen::SparseMatrix<double>;

std::array<double, 3> symmetry_norms(const Sparse& a, Eigen::Index first, Eigen::Index count) {
  const Sparse at = a.transpose();
  const Sparse difference = a - at, sum = a + at;
  std::array<double, 3> norms{0.0, 0.0, 0.0};
  for (Eigen::Index j = first; j < first + count; ++j) {
    for (const auto& [matrix, norm] :
         {std::pair{&a, &norms[0]}, std::pair{&difference, &norms[1]}, std::pair{&sum, &norms[2]}}) {
      double column = 0.0;
      for (Sparse::InnerIterator it(*matrix, j); it; ++it) column += std::abs(it.value());
      *norm = std::max(*norm, column);
    }
  }
  return norms;
}

Symmetry symmetry_of(const std::array<double, 3>& norms) {
  const double round_off = 1e-12 * norms[0];
  if (norms[1] <= round_off) return Symmetry::symmetric;
  if (norms[2] <= round_off) return Symmetry::skew;
  return Symmetry::general;
}

Symmetry symmetry_of(const Sparse& a) {
  const Sparse at = a.transpose();
  // |A + Aᵀ| only when A is not symmetric: one sparse sum per call, as projections make several.
  std::array<double, 3> norms{one_norm(a), one_norm(a - at), std::numeric_limits<double>::infinity()};
  if (symmetry_of(norms) != Symmetry::symmetric) norms[2] = one_norm(a + at);
  return symmetry_of(norms);
}

namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
constexpr Eigen::Index kChunk = 64;  // columns of Φ per pass over a sparse matrix (80 MB for the paper rail)

// Y = A X, X and Y row-major (Y's storage reused when its size fits: no fresh pages per chunk, which cost
// more than the product on this machine): for Aᵀ = ±A, A's CSC arrays read as CSR are ±A, whose product
// Eigen splits by rows between its OpenMP threads; otherwise the column-major product, one pass over A,
// serial.
void times(const Sparse& a, Symmetry symmetry, const RowMajorMatrix& x, RowMajorMatrix& y) {
  if (symmetry == Symmetry::general || !a.isCompressed()) {
    y.noalias() = a * x;
    return;
  }
  const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> transposed(
      a.cols(), a.rows(), a.nonZeros(), a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr());
  y.noalias() = transposed * x;
  if (symmetry == Symmetry::skew) y = -y;
}

// Y = A X and Z = |A| |X| in one pass over a symmetric, compressed A (its CSC arrays read as CSR), the
// rows split between OpenMP threads: each entry and each row of X read once for both products (the quality
// check's residual and its round-off floor, eq. 2.7a; paper rail, 2000 modes: the check 31 s → 28 s).
void times_with_magnitude(const Sparse& a, const RowMajorMatrix& x, RowMajorMatrix& y, RowMajorMatrix& z) {
  y.resize(a.rows(), x.cols());
  z.resize(a.rows(), x.cols());
  const auto* outer = a.outerIndexPtr();
  const auto* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    auto yi = y.row(i), zi = z.row(i);
    yi.setZero(), zi.setZero();
    for (auto k = outer[i]; k < outer[i + 1]; ++k) {
      const auto xj = x.row(inner[k]);
      yi += value[k] * xj;
      zi += std::abs(value[k]) * xj.cwiseAbs();
    }
  }
}

// S (rows.size() x n) with S(k, rows_k) = weights_k (1 without weights): S A is A's rows, weighted.
Sparse row_selection(const std::vector<Eigen::Index>& rows, const std::vector<double>& weights,
                     Eigen::Index n) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    entries.emplace_back(static_cast<Eigen::Index>(k), rows[k], weights.empty() ? 1.0 : weights[k]);
  Sparse selection(static_cast<Eigen::Index>(rows.size()), n);
  selection.setFromTriplets(entries.begin(), entries.end());
  return selection;
}

// The chunk buffers of a pass over Φ's columns: kChunk columns of Φ row-major, A times them (row-major for
// the product, column-major for the GEMM), allocated once for all chunks.
struct ChunkBuffers {
  RowMajorMatrix phi, a_phi;
  Eigen::MatrixXd a_phi_columns;
  // Reallocates only when the width changes (the last chunk).
  void load(const Eigen::MatrixXd& shapes, Eigen::Index begin, Eigen::Index width) {
    phi = shapes.middleCols(begin, width);
  }
};

// Φ_Jᵀ A Φ_J by chunks of the columns J (all when empty) of Φ (OpenBLAS GEMM), the sum over the DOFs on
// `quadrature`'s rows of Φ with its weights (all rows, weight 1, when empty); the lower triangle from the
// upper one for a symmetric or skew A.
Eigen::MatrixXd project_chunked(const Sparse& a, const Eigen::MatrixXd& phi,
                                const std::vector<Eigen::Index>& modes, const DofQuadrature& quadrature,
                                Symmetry symmetry) {
  std::vector<Eigen::Index> columns = modes;
  if (columns.empty()) {
    columns.resize(phi.cols());
    for (Eigen::Index j = 0; j < phi.cols(); ++j) columns[j] = j;
  }
  const Eigen::Index m = static_cast<Eigen::Index>(columns.size());
  // The GEMM's left factor: Φ itself, or its quadrature rows of the columns J gathered once.
  const bool whole = quadrature.dofs.empty() && modes.empty();
  Eigen::MatrixXd gathered;
  if (!whole) {
    gathered = quadrature.dofs.empty() ? Eigen::MatrixXd(phi(Eigen::all, columns))
                                       : Eigen::MatrixXd(phi(quadrature.dofs, columns));
  }
  const Eigen::MatrixXd& left = whole ? phi : gathered;
  // A's rows on the quadrature's DOFs, row-major (Eigen's OpenMP product splits them between threads): A Φ
  // is needed there only.
  Eigen::SparseMatrix<double, Eigen::RowMajor> rows_of_a;
  if (!quadrature.dofs.empty()) rows_of_a = row_selection(quadrature.dofs, quadrature.weights, a.rows()) * a;
  Eigen::MatrixXd projected(m, m);
  ChunkBuffers chunk;
  for (Eigen::Index begin = 0; begin < m; begin += kChunk) {
    const Eigen::Index width = std::min(kChunk, m - begin);
    chunk.phi =
        phi(Eigen::all, std::vector<Eigen::Index>(columns.begin() + begin, columns.begin() + begin + width));
    if (quadrature.dofs.empty()) {
      times(a, symmetry, chunk.phi, chunk.a_phi);
    } else {
      chunk.a_phi.noalias() = rows_of_a * chunk.phi;
    }
    chunk.a_phi_columns = chunk.a_phi;
    const Eigen::Index rows = symmetry == Symmetry::general ? m : begin + width;
    blas::gemm(CblasTrans, 1.0, left.leftCols(rows), chunk.a_phi_columns, 0.0,
               projected.block(0, begin, rows, width));
  }
  if (symmetry != Symmetry::general) {
    const Eigen::MatrixXd upper = projected.transpose();
    projected.triangularView<Eigen::StrictlyLower>() = (symmetry == Symmetry::skew ? -1.0 : 1.0) * upper;
  }
  return projected;
}

Eigen::Index selected_count(const Eigen::VectorXd& omega, const ModeSelection& selection) {
  validate(selection, omega.size(), omega.size());
  if (selection.count) return *selection.count;
  const double f_max = *selection.max_frequency_hz;
  const Eigen::Index count = (omega.array() <= 2.0 * std::numbers::pi * f_max).count();
  if (count == 0) {
    throw InputError(log::cat("mode selection: no mode below ", f_max, " Hz (the lowest is at ",
                              omega(0) / (2.0 * std::numbers::pi), " Hz)"));
  }
  return count;
}

}  // namespace

EigenPairs DenseEigensolver::lowest_modes(const Eigen::SparseMatrix<double>& stiffness,
                                          const Eigen::SparseMatrix<double>& mass,
                                          const ModeSelection& selection) const {
  const Eigen::Index n = stiffness.rows();
  if (n > kMaxDofs) {
    throw InputError("dense eigensolver: " + std::to_string(n) + " DOFs exceed its limit of " +
                     std::to_string(kMaxDofs) + " (a sparse shift-invert solver is needed)");
  }
  require_symmetric(stiffness, "dense eigensolver", "stiffness");
  require_symmetric(mass, "dense eigensolver", "mass");
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(
      Eigen::MatrixXd(stiffness), Eigen::MatrixXd(mass), Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (solver.info() != Eigen::Success) {
    // Say which: a NaN or infinity in either matrix also fails the factorisation.
    for (const auto& [matrix, name] : {std::pair{&stiffness, "stiffness"}, {&mass, "mass"}}) {
      for (Eigen::Index k = 0; k < matrix->outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(*matrix, k); it; ++it)
          if (!std::isfinite(it.value()))
            throw NumericalError(log::cat("dense eigensolver: the ", name, " matrix has a non-finite entry ",
                                          it.value(), " at (", it.row(), ", ", it.col(), ")"));
    }
    throw NumericalError("dense eigensolver: failed: the mass matrix is not positive definite");
  }
  const Eigen::VectorXd& lambda = solver.eigenvalues();  // ascending
  // A positive semi-definite K gives λ ≥ 0 up to round-off of order ε‖K‖/‖M‖.
  const double round_off = 1e-10 * lambda.cwiseAbs().maxCoeff();
  if (lambda(0) < -round_off) {
    throw NumericalError(log::cat("dense eigensolver: negative eigenvalue ", lambda(0),
                                  " (the stiffness matrix is not positive semi-definite)"));
  }
  const Eigen::VectorXd omega = lambda.cwiseMax(0.0).cwiseSqrt();
  const Eigen::Index m = selected_count(omega, selection);
  // Eigen normalises the eigenvectors of Ax = λBx to ΦᵀMΦ = I.
  return {omega.head(m), solver.eigenvectors().leftCols(m)};
}

Eigen::MatrixXd symmetric_times(const Sparse& a, const Eigen::Ref<const Eigen::MatrixXd>& x) {
  RowMajorMatrix y;
  times(a, Symmetry::symmetric, x, y);
  return y;
}

void m_orthonormalise_ascending(const Sparse& mass, Eigen::MatrixXd& phi) {
  const Eigen::LLT<Eigen::MatrixXd, Eigen::Upper> cholesky(
      project_chunked(mass, phi, {}, {}, symmetry_of(mass)));
  if (cholesky.info() != Eigen::Success) {
    throw NumericalError("M-orthonormalisation: the modes are linearly dependent (Gram matrix not definite)");
  }
  blas::solve_upper_on_right(Eigen::MatrixXd(cholesky.matrixU()), phi);
}

Eigen::MatrixXd project_sparse(const Sparse& a, const Eigen::MatrixXd& phi) {
  return project_sparse(a, phi, {}, {});
}

Eigen::MatrixXd project_sparse(const Sparse& a, const Eigen::MatrixXd& phi,
                               const std::vector<Eigen::Index>& modes, const DofQuadrature& quadrature) {
  return project_sparse(a, phi, modes, quadrature, symmetry_of(a));
}

Eigen::MatrixXd project_sparse(const Sparse& a, const Eigen::MatrixXd& phi,
                               const std::vector<Eigen::Index>& modes, const DofQuadrature& quadrature,
                               Symmetry symmetry) {
  std::vector<bool> used(a.rows(), false);
  for (Eigen::Index j = 0; j < a.outerSize(); ++j) {
    for (Sparse::InnerIterator it(a, j); it; ++it) {
      if (it.value() != 0.0) used[it.row()] = used[j] = true;
    }
  }
  std::vector<Eigen::Index> dofs, position(a.rows(), -1);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    if (used[i]) position[i] = static_cast<Eigen::Index>(dofs.size()), dofs.push_back(i);
  }
  if (static_cast<Eigen::Index>(dofs.size()) == a.rows()) {
    return project_chunked(a, phi, modes, quadrature, symmetry);
  }
  // A = Sᵀ A_s S with S the selection of the DOFs A touches: ΦᵀAΦ = (SΦ)ᵀ A_s (SΦ), the quadrature's
  // rows among them.
  const Sparse selection = row_selection(dofs, {}, a.rows());
  const Sparse restricted = selection * a * selection.transpose();
  DofQuadrature on_used;
  for (std::size_t k = 0; k < quadrature.dofs.size(); ++k) {
    if (position[quadrature.dofs[k]] < 0) continue;
    on_used.dofs.push_back(position[quadrature.dofs[k]]);
    on_used.weights.push_back(quadrature.weights[k]);
  }
  if (!quadrature.dofs.empty() && on_used.dofs.empty()) {
    const Eigen::Index m = modes.empty() ? phi.cols() : static_cast<Eigen::Index>(modes.size());
    return Eigen::MatrixXd::Zero(m, m);
  }
  return project_chunked(restricted, phi(dofs, Eigen::all), modes, on_used, symmetry);
}

Eigen::MatrixXd mass_times_rigid_basis(const Sparse& mass, const Eigen::MatrixXd& fields) {
  if (fields.cols() == 0) return Eigen::MatrixXd(mass.rows(), 0);
  const Eigen::MatrixXd mass_fields = symmetric_times(mass, fields);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(fields.transpose() * mass_fields);
  const Eigen::VectorXd& d = gram.eigenvalues();
  Eigen::Index kept = 0;
  Eigen::MatrixXd scale(fields.cols(), fields.cols());
  for (Eigen::Index j = 0; j < d.size(); ++j) {
    if (d(j) > 1e-12 * d.maxCoeff()) scale.col(kept++) = gram.eigenvectors().col(j) / std::sqrt(d(j));
  }
  return mass_fields * scale.leftCols(kept);
}

namespace {

// β = ‖K φ‖ / (‖K‖₁ ‖φ‖) (eq. 2.7b) of the columns of φ.
Eigen::VectorXd null_backward_errors(const Sparse& stiffness, const Eigen::MatrixXd& phi) {
  const Eigen::MatrixXd k_phi = symmetric_times(stiffness, phi);
  return k_phi.colwise().norm().transpose().cwiseQuotient(one_norm(stiffness) *
                                                          phi.colwise().norm().transpose());
}

}  // namespace

QualityRows whole_model_rows(const Sparse& stiffness, const Sparse& mass,
                             const Eigen::MatrixXd& rigid_fields) {
  return {0,
          stiffness.rows(),
          one_norm(stiffness),
          one_norm(mass),
          symmetry_of(stiffness),
          symmetry_of(mass),
          mass_times_rigid_basis(mass, rigid_fields),
          {}};
}

ModeQuality mode_quality(const Sparse& stiffness, const Sparse& mass, const EigenPairs& modes,
                         const Eigen::MatrixXd& rigid_fields) {
  return mode_quality(stiffness, mass, modes, whole_model_rows(stiffness, mass, rigid_fields));
}

ModeQuality mode_quality(const Sparse& stiffness, const Sparse& mass, const EigenPairs& modes,
                         const QualityRows& rows) {
  const double k_norm = rows.stiffness_norm, m_norm = rows.mass_norm;
  ModeQuality quality;
  quality.zero_eigenvalue_limit = kZeroEigenvalue * k_norm / m_norm;
  const Eigen::Index m = modes.omega.size();
  if (m == 0) return quality;
  quality.backward_error.resize(m);
  quality.relative_residual.resize(m);
  quality.round_off_floor.resize(m);
  quality.zero_backward_error.resize(m);
  quality.rigid_content.resize(m);
  const Symmetry k_symmetry = rows.stiffness_symmetry, m_symmetry = rows.mass_symmetry;
  // A rigid-body mode with K φ = 0 exactly: no digits to lose, nothing to compare.
  const double inf = std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd& mass_rigid = rows.mass_rigid;  // M R̂ (eq. 2.7c)
  const bool fused = k_symmetry == Symmetry::symmetric && stiffness.isCompressed();
  const Sparse k_magnitude = fused ? Sparse() : Sparse(stiffness.cwiseAbs());
  auto sum_over_ranks = [&](double* sums, Eigen::Index size) {
    if (rows.sum_over_ranks) rows.sum_over_ranks(sums, size);
  };
  const Eigen::Index first = rows.begin, count = rows.count;
  const auto own_shapes = modes.shapes.middleRows(first, count);
  ChunkBuffers chunk, magnitude, mass_chunk;
  for (Eigen::Index begin = 0; begin < m; begin += kChunk) {
    const Eigen::Index width = std::min(kChunk, m - begin);
    chunk.load(modes.shapes, begin, width);
    if (fused) {
      times_with_magnitude(stiffness, chunk.phi, chunk.a_phi, magnitude.a_phi);
    } else {
      times(stiffness, k_symmetry, chunk.phi, chunk.a_phi);
      magnitude.phi = chunk.phi.cwiseAbs();
      times(k_magnitude, k_symmetry, magnitude.phi, magnitude.a_phi);
    }
    times(mass, m_symmetry, chunk.phi, mass_chunk.a_phi);
    const RowMajorMatrix &k_phi = chunk.a_phi, &m_phi = mass_chunk.a_phi;
    // Squared norms of the chunk's columns, row by row (contiguous in the row-major chunks): residual,
    // response, its magnitude, φ and φᵀMφ.
    const Eigen::ArrayXd lambda = modes.omega.segment(begin, width).array().square();
    Eigen::ArrayXXd sums = Eigen::ArrayXXd::Zero(width, 5);
    for (Eigen::Index i = first; i < first + count; ++i) {
      sums.col(0) += (k_phi.row(i).array().transpose() - lambda * m_phi.row(i).array().transpose()).square();
      sums.col(1) += k_phi.row(i).array().transpose().square();
      sums.col(2) += magnitude.a_phi.row(i).array().transpose().square();
      sums.col(3) += chunk.phi.row(i).array().transpose().square();
      sums.col(4) += chunk.phi.row(i).array().transpose() * m_phi.row(i).array().transpose();
    }
    sum_over_ranks(sums.data(), sums.size());
    const Eigen::ArrayXd residual = sums.col(0).sqrt(), response = sums.col(1).sqrt(),
                         magnitude_response = sums.col(2).sqrt(), norm = sums.col(3).sqrt(),
                         mass_norm = sums.col(4);
    for (Eigen::Index j = 0; j < width; ++j) {
      quality.backward_error(begin + j) = residual(j) / ((k_norm + lambda(j) * m_norm) * norm(j));
      quality.relative_residual(begin + j) =
          response(j) > 0.0 ? residual(j) / response(j) : (residual(j) > 0.0 ? inf : 0.0);
      quality.round_off_floor(begin + j) =
          response(j) > 0.0 ? std::numeric_limits<double>::epsilon() * magnitude_response(j) / response(j)
                            : inf;
      quality.zero_backward_error(begin + j) = response(j) / (k_norm * norm(j));
    }
    // c = ‖R̂ᵀ M φ‖² / φᵀMφ (eq. 2.7c).
    if (mass_rigid.cols() == 0) {
      quality.rigid_content.segment(begin, width).setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      Eigen::MatrixXd overlap = mass_rigid.transpose() * own_shapes.middleCols(begin, width);
      sum_over_ranks(overlap.data(), overlap.size());
      quality.rigid_content.segment(begin, width) =
          overlap.colwise().squaredNorm().transpose().array() / mass_norm;
    }
    // ΦᵀMΦ − I on the chunk's columns (OpenBLAS GEMM), above the diagonal only when M is symmetric.
    const Eigen::Index gram_rows = m_symmetry == Symmetry::general ? m : begin + width;
    mass_chunk.a_phi_columns = m_phi.middleRows(first, count);
    Eigen::MatrixXd gram = blas::transposed_product(own_shapes.leftCols(gram_rows), mass_chunk.a_phi_columns);
    sum_over_ranks(gram.data(), gram.size());
    gram.block(begin, 0, width, width).diagonal().array() -= 1.0;
    // A NaN, once seen, is the error (std::max would drop it).
    const double chunk_error = gram.cwiseAbs().maxCoeff<Eigen::PropagateNaN>();
    if (!std::isnan(quality.orthonormality_error) && !(chunk_error <= quality.orthonormality_error))
      quality.orthonormality_error = chunk_error;
  }
  // Zero and rigid-body modes (eq. 2.7d); NaN fails every test.
  quality.zero = Eigen::VectorXi::Zero(m);
  quality.rigid = Eigen::VectorXi::Zero(m);
  quality.max_backward_error = quality.backward_error.maxCoeff<Eigen::PropagateNaN>();
  for (Eigen::Index r = 0; r < m; ++r) {
    quality.zero(r) = modes.omega(r) * modes.omega(r) <= quality.zero_eigenvalue_limit &&
                      quality.zero_backward_error(r) <= kZeroBackwardError;
    quality.rigid(r) = quality.zero(r) && 1.0 - quality.rigid_content(r) <= kRigidContentDefect;
    const double rho = quality.relative_residual(r);  // a NaN kept
    if (!quality.rigid(r) && (std::isnan(rho) || rho > quality.max_relative_residual)) {
      quality.max_relative_residual = rho;
    }
  }
  quality.rigid_count = quality.rigid.sum();
  return quality;
}

bool separate_rigid_modes(const Sparse& stiffness, const Sparse& mass, const Eigen::MatrixXd& rigid_fields,
                          EigenPairs& modes) {
  // The zero-frequency modes of eq. 2.7d: ω² ≤ λ₀, then β ≤ β₀ of those few.
  const double lambda_zero = kZeroEigenvalue * one_norm(stiffness) / one_norm(mass);
  std::vector<Eigen::Index> low;
  for (Eigen::Index r = 0; r < modes.omega.size(); ++r) {
    if (modes.omega(r) * modes.omega(r) <= lambda_zero) low.push_back(r);
  }
  if (low.empty() || rigid_fields.cols() == 0) return false;
  const Eigen::VectorXd beta = null_backward_errors(stiffness, modes.shapes(Eigen::all, low));
  std::vector<Eigen::Index> zero;
  for (size_t k = 0; k < low.size(); ++k) {
    if (beta(static_cast<Eigen::Index>(k)) <= kZeroBackwardError) zero.push_back(low[k]);
  }
  if (zero.empty()) return false;
  const Eigen::MatrixXd phi = modes.shapes(Eigen::all, zero);
  const Eigen::MatrixXd overlap = phi.transpose() * mass_times_rigid_basis(mass, rigid_fields);  // Φ_Zᵀ M R̂
  const Eigen::ArrayXd content = overlap.rowwise().squaredNorm().array();
  if ((content <= kRigidContentDefect || 1.0 - content <= kRigidContentDefect).all()) return false;
  // Φ_Z U: the columns of U in descending singular value, the rigid-body motions first.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(overlap, Eigen::ComputeFullU);
  const Eigen::MatrixXd rotated = phi * svd.matrixU();
  const Eigen::MatrixXd k_rotated = symmetric_times(stiffness, rotated);
  const Eigen::MatrixXd m_rotated = symmetric_times(mass, rotated);
  std::vector<std::pair<double, Eigen::Index>> rayleigh;
  for (Eigen::Index j = 0; j < rotated.cols(); ++j) {
    rayleigh.emplace_back(rotated.col(j).dot(k_rotated.col(j)) / rotated.col(j).dot(m_rotated.col(j)), j);
  }
  std::stable_sort(rayleigh.begin(), rayleigh.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t k = 0; k < zero.size(); ++k) {
    modes.omega(zero[k]) = std::sqrt(std::max(rayleigh[k].first, 0.0));
    modes.shapes.col(zero[k]) = rotated.col(rayleigh[k].second);
  }
  return true;
}

namespace {

// "a, b, c" of at most eight modes, then "..." (a message names the modes it is about).
std::string mode_list(const std::vector<Eigen::Index>& modes) {
  std::string text;
  for (size_t k = 0; k < std::min<size_t>(modes.size(), 8); ++k)
    text += log::cat(k > 0 ? ", " : "", modes[k]);
  return modes.size() > 8 ? text + ", ..." : text;
}

}  // namespace

void require_accurate(const ModeQuality& quality) {
  // Far above the n ε of a backward-stable solve, far below an error that would show in a response.
  constexpr double kTolerance = 1e-8;
  // ρ of an exact eigenvector in double precision is up to its floor; a solver adds its own rounding: the
  // dense solver (Cholesky of M, QR) reaches 15 floors on the lowest mode of the test rail, ARPACK's and the
  // block Lanczos's 30, while the block Lanczos before its start-block fix left 830 floors there and 1e3-1e5
  // on the paper rail (2.9e-6 at mode 400; docs/validation.md).
  constexpr double kFloors = 100.0;
  // Every gate reads "not within": a NaN fails it.
  if (!(quality.max_backward_error <= kTolerance)) {
    Eigen::Index worst = 0;
    quality.backward_error.maxCoeff<Eigen::PropagateNaN>(&worst);
    throw NumericalError(log::cat("eigensolver: mode ", worst, " has backward error ",
                                  quality.max_backward_error, " (allowed 1e-8)"));
  }
  // Zero-frequency modes that are not rigid-body motions (eq. 2.7d): K φ = 0 to round-off, but φ is not
  // t + θ × x; their ρ is 0/0 and no accuracy test applies: a model error, reported as such.
  auto flag = [](const Eigen::VectorXi& flags, Eigen::Index r) { return r < flags.size() && flags(r) != 0; };
  std::vector<Eigen::Index> loose;
  double largest_content = 0.0;
  bool unknown_content = false;
  for (Eigen::Index r = 0; r < quality.relative_residual.size(); ++r) {
    if (!flag(quality.zero, r) || flag(quality.rigid, r)) continue;
    loose.push_back(r);
    unknown_content = unknown_content || std::isnan(quality.rigid_content(r));
    if (!std::isnan(quality.rigid_content(r)))
      largest_content = std::max(largest_content, quality.rigid_content(r));
  }
  if (!loose.empty()) {
    throw InputError(log::cat(
        "eigensolver: ", loose.size(), " zero-frequency mode(s) (", mode_list(loose), ") beside ",
        quality.rigid_count, " rigid-body modes, ",
        unknown_content
            ? "with no rigid-body fields to compare with (the FE model holds no node coordinates: an FE "
              "artifact older than railmodal.fe version 3; re-run railmodal-assemble)"
            : log::cat("not rigid-body motions (rigid content <= ", largest_content,
                       "): a mechanism, or a missing connection or constraint")));
  }
  for (Eigen::Index r = 0; r < quality.relative_residual.size(); ++r) {
    if (flag(quality.rigid, r)) continue;  // ρ is 0/0: eq. 2.7d decides
    const double allowed = std::max(kTolerance, kFloors * quality.round_off_floor(r));
    if (!(quality.relative_residual(r) <= allowed)) {
      throw NumericalError(
          log::cat("eigensolver: mode ", r, " has relative residual |K phi - w^2 M phi| / |K phi| = ",
                   quality.relative_residual(r), ", above 1e-8 and 100 times its round-off floor ",
                   quality.round_off_floor(r), " (an unconverged mode)"));
    }
  }
  if (!(quality.orthonormality_error <= kTolerance)) {
    throw NumericalError(log::cat("eigensolver: modes not M-orthonormal, max |PhiT M Phi - I| = ",
                                  quality.orthonormality_error));
  }
}

}  // namespace railmodal::modal
