#include "modal/block_lanczos.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "modal/blas.hpp"
#include "modal/eigensolver.hpp"
#include "modal/shifted_pencil.hpp"

namespace railmodal::modal {

namespace {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;
using Sparse = Eigen::SparseMatrix<double>;
using Columns = Eigen::Ref<const Matrix>;

// DGKS criterion (ARPACK's dsaitr): a projection that keeps more than 1/√2 of a vector's norm left it
// orthogonal to working precision; one that keeps less is repeated.
constexpr double kKeptNorm = 0.717;
constexpr int kMaxProjections = 3;  // the first and two refinements, then the vector is in the span
// Smallest Cholesky pivot of a unit-column Gram matrix accepted: condition κ ≲ 1e6, whose loss of
// orthogonality ε κ² ≈ 1e-4 the second Cholesky–QR pass removes.
constexpr double kMinPivot = 1e-6;
constexpr Eigen::Index kRowChunk = 2048;  // rows per GEMM of the in-place restart

using blas::product;
using blas::subtract_product;
using blas::transposed_product;

// Eigen's own products (Rayleigh–Ritz, the small matrices) serial while the solver runs, for the same
// reason; the caller's setting restored after.
class SerialEigen {
 public:
  SerialEigen() : threads_(Eigen::nbThreads()) { Eigen::setNbThreads(1); }
  ~SerialEigen() { Eigen::setNbThreads(threads_); }
  SerialEigen(const SerialEigen&) = delete;
  SerialEigen& operator=(const SerialEigen&) = delete;

 private:
  int threads_;
};

Matrix random_block(Eigen::Index rows, Eigen::Index columns, std::mt19937_64& random) {
  std::normal_distribution<double> normal;
  Matrix x(rows, columns);
  for (double& entry : x.reshaped()) entry = normal(random);
  return x;
}

double m_norm(const Vector& x, const Vector& mx) {
  return std::sqrt(std::max(x.dot(mx), 0.0));
}

// x ← x − V a with a = (M V)ᵀ x = Vᵀ M x (classical Gram–Schmidt); returns a.
Vector project_out(const Columns& v, const Columns& mv, Vector& x) {
  const Vector a = mv.transpose() * x;
  x.noalias() -= v * a;
  return a;
}

// Y = V C + Q R; Y becomes Q (M-orthonormal, M-orthogonal to V), possibly with fewer columns.
struct Projection {
  Matrix c, r;
};

// Column by column, the fallback of the block passes: each column projected against V and the columns
// before it until a projection keeps 1/√2 of its norm, then normalised; M x recomputed after every
// projection, since an update of it would carry the round-off of the cancelled part. A column that
// loses its norm three times is in the span to round-off: it is replaced by a random vector orthogonal
// to both (its row of R zero, as ARPACK restarts an invariant subspace), or dropped when none fits
// (the basis spans the space).
Projection orthonormalise_by_columns(const Columns& v, const Columns& mv, const Sparse& mass, Matrix& y,
                                     Matrix& my, std::mt19937_64& random) {
  const Eigen::Index n = y.rows(), w = y.cols();
  Matrix q(n, w), mq(n, w);
  Projection result{Matrix::Zero(v.cols(), w), Matrix::Zero(w, w)};
  Eigen::Index width = 0;
  // The M-norm of x once orthogonal (M x in mx), 0 when lost; the coefficients go to column j (j ≥ 0).
  auto orthogonalise = [&](Vector& x, Vector& mx, Eigen::Index j) {
    mx = mass * x;
    double norm = m_norm(x, mx);
    for (int pass = 0; pass < kMaxProjections && norm > 0.0; ++pass) {
      const Vector a = project_out(v, mv, x);
      const Vector b = project_out(q.leftCols(width), mq.leftCols(width), x);
      if (j >= 0) result.c.col(j) += a, result.r.col(j).head(width) += b;
      mx = mass * x;
      const double kept = m_norm(x, mx);
      if (kept > kKeptNorm * norm) return kept;
      norm = kept;
    }
    return 0.0;
  };
  auto append = [&](const Vector& x, const Vector& mx, double norm) {
    q.col(width) = x / norm;
    mq.col(width++) = mx / norm;
  };
  for (Eigen::Index j = 0; j < w; ++j) {
    Vector x = y.col(j), mx;
    if (const double norm = orthogonalise(x, mx, j); norm > 0.0) {
      result.r(width, j) = norm;
      append(x, mx, norm);
      continue;
    }
    x = random_block(n, 1, random);
    if (const double norm = orthogonalise(x, mx, -1); norm > 0.0) append(x, mx, norm);
  }
  y = q.leftCols(width);
  my = mq.leftCols(width);
  result.r.conservativeResize(width, w);
  return result;
}

// YᵀMY of a block scaled to a unit diagonal, and the scale: its columns' M-norms.
struct UnitGram {
  Matrix gram;
  Vector norms;
};

UnitGram unit_gram(const Matrix& y, const Matrix& my) {
  const Matrix gram = transposed_product(y, my);
  UnitGram unit{0.5 * (gram + gram.transpose()), gram.diagonal().cwiseMax(0.0).cwiseSqrt()};
  const Vector inverse = unit.norms.cwiseInverse();
  unit.gram = inverse.asDiagonal() * unit.gram * inverse.asDiagonal();
  return unit;
}

// Y ← Y R⁻¹, M Y ← (M Y) R⁻¹ with RᵀR = YᵀMY (Cholesky–QR in the M inner product, `unit` the block's
// unit_gram); none, Y unchanged, when the columns scaled to unit norm are too near dependence (pivot below
// kMinPivot).
std::optional<Matrix> cholesky_qr(Matrix& y, Matrix& my, const UnitGram& unit) {
  if (!(unit.norms.minCoeff() > 0.0)) return std::nullopt;
  const Eigen::LLT<Matrix> cholesky(unit.gram);
  if (cholesky.info() != Eigen::Success || !(cholesky.matrixLLT().diagonal().minCoeff() > kMinPivot)) {
    return std::nullopt;
  }
  const Matrix r = Matrix(cholesky.matrixU()) * unit.norms.asDiagonal();
  blas::solve_upper_on_right(r, y);
  blas::solve_upper_on_right(r, my);
  return r;
}

Eigen::ArrayXd squared_m_norms(const Matrix& y, const Matrix& my) {
  return y.cwiseProduct(my).colwise().sum().transpose().array();
}

// Smallest eigenvalue of the unit-column Gram matrix YᵀMY for which one Gram–Schmidt pass is enough: the
// Cholesky–QR after it multiplies the block's components along V (round-off, ~ε after a pass that kept
// 1/√2 of each norm) by 1/√λ_min ≤ 4, and its own loss of orthogonality ε κ² stays below 16 ε (eq. 2.6g).
constexpr double kSinglePassGram = 1.0 / 16.0;

double smallest_eigenvalue(const UnitGram& unit) {
  if (!(unit.norms.minCoeff() > 0.0)) return 0.0;  // a null or NaN column: two passes
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(unit.gram, Eigen::EigenvaluesOnly);
  return eigen.info() == Eigen::Success ? eigen.eigenvalues()(0) : 0.0;
}

// Y ← Q, M Y in `my`, with Y = V H + Q R: passes of block classical Gram–Schmidt against V (BLAS-3), M Y
// recomputed after each (a sparse product: cheaper than updating it by M V once V has more columns than M
// has entries per row, and free of the update's round-off). One pass is enough when it kept more than 1/√2
// of every column's norm (ARPACK's DGKS test) and the block is well conditioned (kSinglePassGram): the
// normal case after the recurrence's local step (expand), which leaves Y nearly M-orthogonal to V. Otherwise
// Cholesky–QR and a second pass; a pass that cannot guarantee orthogonality (an ill-conditioned block, or in
// the second pass a column that keeps less than 1/√2 of its norm: it was mostly in span V) is redone
// column by column.
Projection orthonormalise(const Columns& v, const Columns& mv, const Sparse& mass, Matrix& y, Matrix& my,
                          std::mt19937_64& random) {
  const Eigen::Index w = y.cols();
  Projection total{Matrix::Zero(v.cols(), w), Matrix::Identity(w, w)};
  my = symmetric_times(mass, y);
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::ArrayXd before = squared_m_norms(y, my);
    Projection step{transposed_product(mv, y), {}};
    subtract_product(y, v, step.c);
    my = symmetric_times(mass, y);
    const bool kept = (squared_m_norms(y, my) >= kKeptNorm * kKeptNorm * before).all();
    const UnitGram unit = unit_gram(y, my);
    const bool last = pass == 1 || (kept && smallest_eigenvalue(unit) >= kSinglePassGram);
    std::optional<Matrix> r;
    if (kept || pass == 0) r = cholesky_qr(y, my, unit);
    // Closing after one pass: Cholesky–QR once more on the block alone (no pass over V), which takes its
    // columns' mutual orthogonality from ε κ² back to ε.
    if (r && last) {
      if (const std::optional<Matrix> again = cholesky_qr(y, my, unit_gram(y, my))) r = (*again * *r).eval();
    }
    if (r) {
      step.r = std::move(*r);
    } else {
      const Projection columns = orthonormalise_by_columns(v, mv, mass, y, my, random);
      step.c += columns.c;
      step.r = columns.r;
    }
    // Y₀ = V C + Y R before the pass, Y = V C' + Q R' in it: Y₀ = V (C + C' R) + Q R' R.
    total.c += step.c * total.r;
    total.r = step.r * total.r;
    if (last || !r) break;
  }
  return total;
}

// The Krylov basis V (M-orthonormal), M V, and the projected operator T = Vᵀ M OP V. Columns
// [0, size) are expanded (OP applied, their columns of T known); the `next` columns after them are the
// next block X, with OP V = V T + X B: B = `coupling` (next x size), R on the last expanded block
// and zero before it after an expansion, B S after a restart (eq. 2.6g).
struct Basis {
  Matrix v, mv, t, coupling;
  Eigen::Index size = 0, next = 0;
  Eigen::Index coupled_from = 0;  // B's columns before this one are zero (all but the last block's)
};

void set_next_block(Basis& basis, const Matrix& x, const Matrix& mx) {
  basis.next = x.cols();
  basis.v.middleCols(basis.size, basis.next) = x;
  basis.mv.middleCols(basis.size, basis.next) = mx;
}

// Adds the next block X to the basis: Y = OP X = (K − σM)⁻¹ (M X), one solve for all its columns. First
// the recurrence's local step, Y ← Y − X A − V Bᵀ with A = (M X)ᵀ Y and the known coupling B (its nonzero
// columns only: the last block's, or the kept Ritz vectors' after a restart), which removes the bulk of Y
// reading one block of V; then Y is orthonormalised against the whole basis. T's new columns from the
// recurrence, as ARPACK's: Bᵀ above the diagonal block, Xᵀ M Y on it; the projections on the older vectors,
// zero in exact arithmetic, are the solve's forward error (~ ε κ(K − σM) θ_max, above the tolerance of the
// small |θ| wanted) and round-off, removed from the vectors by the reorthogonalisation and left out of T,
// so that they do not hold back the convergence test (eq. 2.6g).
void expand(ShiftedPencil& pencil, const Sparse& mass, Basis& basis, std::mt19937_64& random) {
  const Eigen::Index c = basis.size, w = basis.next, p = c + w, from = basis.coupled_from;
  Matrix y = basis.mv.middleCols(c, w), my;
  pencil.solve(y.data(), w);
  Matrix local = Matrix::Zero(p - from, w);
  local.topRows(c - from) = basis.coupling.middleCols(from, c - from).transpose();
  local.bottomRows(w) = transposed_product(basis.mv.middleCols(c, w), y);
  subtract_product(y, basis.v.middleCols(from, p - from), local);
  Projection projection = orthonormalise(basis.v.leftCols(p), basis.mv.leftCols(p), mass, y, my, random);
  projection.c.bottomRows(w) += local.bottomRows(w);
  basis.t.block(0, c, c, w) = basis.coupling.transpose();
  basis.t.block(c, 0, w, c) = basis.coupling;
  basis.t.block(c, c, w, w) = 0.5 * (projection.c.bottomRows(w) + projection.c.bottomRows(w).transpose());
  basis.size = p;
  basis.coupling = Matrix::Zero(y.cols(), p);
  basis.coupling.rightCols(w) = projection.r;
  basis.coupled_from = c;
  set_next_block(basis, y, my);
}

// Ritz pairs (θ, V s) of T, ordered by |θ| descending (nearest σ first), with their residuals
// ‖OP V s − θ V s‖_M = ‖B s‖ (eq. 2.6g).
struct Ritz {
  Vector theta, residual;
  Matrix s;
};

Ritz rayleigh_ritz(const Basis& basis) {
  const Eigen::Index m = basis.size;
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(basis.t.topLeftCorner(m, m));
  if (eigen.info() != Eigen::Success) {
    throw NumericalError("block Lanczos: the eigensolver of the projected matrix failed");
  }
  std::vector<Eigen::Index> order(m);
  std::iota(order.begin(), order.end(), 0);
  const Vector& theta = eigen.eigenvalues();
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index a, Eigen::Index b) { return std::abs(theta(a)) > std::abs(theta(b)); });
  Ritz ritz{theta(order), Vector::Zero(m), eigen.eigenvectors()(Eigen::all, order)};
  if (basis.next > 0) ritz.residual = (basis.coupling * ritz.s).colwise().norm().transpose();
  return ritz;
}

// V(:, 0:k) ← V(:, 0:m) S in place, chunk of rows by chunk (a row of V S needs only that row of V).
void rotate(Matrix& v, Eigen::Index m, const Matrix& s) {
  for (Eigen::Index row = 0; row < v.rows(); row += kRowChunk) {
    const Eigen::Index rows = std::min(kRowChunk, v.rows() - row);
    const Matrix chunk = product(v.block(row, 0, rows, m), s);
    v.block(row, 0, rows, s.cols()) = chunk;
  }
}

// Krylov–Schur thick restart: V ← V S_k (the k Ritz vectors nearest σ), T ← diag(θ_k), B ← B S_k; the
// next block stays, M-orthogonal to them.
void restart(Basis& basis, const Ritz& ritz, Eigen::Index keep) {
  const Matrix s = ritz.s.leftCols(keep);
  rotate(basis.v, basis.size, s);
  rotate(basis.mv, basis.size, s);
  for (Eigen::Index j = 0; j < basis.next; ++j) {  // ascending: a source column is read before overwritten
    basis.v.col(keep + j) = basis.v.col(basis.size + j);
    basis.mv.col(keep + j) = basis.mv.col(basis.size + j);
  }
  basis.t.topLeftCorner(keep, keep) = ritz.theta.head(keep).asDiagonal();
  basis.coupling = basis.coupling * s;
  basis.coupled_from = 0;
  basis.size = keep;
}

// The converged Ritz pairs among the `wanted` nearest σ as eigenpairs λ = σ + 1/θ, λ ascending, each
// vector purified by one step of inverse iteration, y ← OP y / θ = y + X B s / θ (ARPACK's dseupd does the
// same in mode 3): the residual of y', (K − λM) y' = −M X B s / θ², is the Ritz estimate ‖B s‖ scaled by M,
// where that of y, −(K − σM) X B s / θ, carries the large eigenvalues of K left in X (eq. 2.6h).
Pairs converged_pairs(const Basis& basis, const Ritz& ritz, Eigen::Index wanted, double sigma,
                      double tolerance) {
  std::vector<Eigen::Index> chosen;
  for (Eigen::Index i = 0; i < wanted; ++i) {
    if (ritz.theta(i) != 0.0 && ritz.residual(i) <= tolerance * std::abs(ritz.theta(i))) chosen.push_back(i);
  }
  std::sort(chosen.begin(), chosen.end(),
            [&](Eigen::Index a, Eigen::Index b) { return 1.0 / ritz.theta(a) < 1.0 / ritz.theta(b); });
  const Vector inverse_theta = ritz.theta(chosen).array().inverse();
  const Matrix s = ritz.s(Eigen::all, chosen);
  Pairs pairs{(sigma + inverse_theta.array()).matrix(), product(basis.v.leftCols(basis.size), s)};
  if (basis.next > 0) {
    const Matrix correction = basis.coupling * s * inverse_theta.asDiagonal();
    blas::gemm(CblasNoTrans, 1.0, basis.v.middleCols(basis.size, basis.next), correction, 1.0, pairs.vectors);
  }
  return pairs;
}

}  // namespace

Pairs block_nearest_eigenpairs(ShiftedPencil& pencil, const Sparse& mass, Eigen::Index nev,
                               const BlockLanczosOptions& options, std::optional<double> reach_down_to) {
  const Eigen::Index n = pencil.size();
  if (nev < 1 || nev >= n) {
    throw InputError(log::cat("block Lanczos: ", nev, " eigenpairs requested of a pencil of size ", n));
  }
  if (options.block_size < 1) throw InputError("block Lanczos: the block size must be positive");
  const SerialEigen serial;
  const Eigen::Index b = std::min(options.block_size, n);
  // ARPACK's basis is 2 nev + 20 vectors; with blocks, room for the nev wanted plus as many again and
  // two blocks (eq. 2.6g).
  Eigen::Index max_basis = std::min(n, 2 * nev + 2 * b), capacity = max_basis + b;
  Basis basis{Matrix(n, capacity), Matrix(n, capacity), Matrix::Zero(capacity, capacity), {}};
  std::mt19937_64 random(options.seed);
  // The start block in the range of OP (ARPACK's dgetv0 does the same): a random block has components
  // along every eigenvector of K, which the Ritz vectors would keep at round-off times their size, and
  // K's large eigenvalues turn into residuals (eq. 2.6g).
  Matrix x = symmetric_times(mass, random_block(n, b, random)), mx;
  pencil.solve(x.data(), b);
  orthonormalise(basis.v.leftCols(0), basis.mv.leftCols(0), mass, x, mx, random);
  set_next_block(basis, x, mx);
  basis.coupling = Matrix::Zero(basis.next, 0);

  for (int restarts = 0;; ++restarts) {
    while (basis.next > 0 && basis.size + basis.next <= max_basis) expand(pencil, mass, basis, random);
    const Ritz ritz = rayleigh_ritz(basis);
    const Eigen::Index wanted = std::min(nev, basis.size);
    Eigen::Index converged = 0;
    for (Eigen::Index i = 0; i < wanted; ++i) {
      converged += ritz.residual(i) <= options.tolerance * std::abs(ritz.theta(i));
    }
    // The nev nearest all converged but short of `reach_down_to`: more wanted, the basis room grown for
    // them, the Krylov space kept and expanded further (a new run would recompute the converged ones).
    if (reach_down_to && converged == nev && basis.next > 0 && nev < n - 1 &&
        pencil.shift() - ritz.theta.head(nev).cwiseInverse().cwiseAbs().maxCoeff() > *reach_down_to) {
      nev = std::min(n - 1, nev * 3 / 2);
      max_basis = std::min(n, 2 * nev + 2 * b);
      capacity = max_basis + b;
      basis.v.conservativeResize(Eigen::NoChange, capacity);
      basis.mv.conservativeResize(Eigen::NoChange, capacity);
      basis.t.conservativeResizeLike(Matrix::Zero(capacity, capacity));
      continue;
    }
    // basis.next == 0: V spans an invariant subspace, its Ritz pairs are exact.
    if (converged == nev || basis.next == 0 || restarts == options.max_restarts) {
      return converged_pairs(basis, ritz, wanted, pencil.shift(), options.tolerance);
    }
    // Keep the nev wanted plus up to half the room again for the converged ones (ARPACK's dsaup2 rule).
    const Eigen::Index keep =
        std::min(nev + std::min(converged, (max_basis - nev) / 2), max_basis - basis.next);
    restart(basis, ritz, keep);
  }
}

}  // namespace railmodal::modal
