#include "modal/slicing_eigensolver.hpp"

#include <arpack/arpack.h>
#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::modal {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

double hz(double lambda) {
  return std::sqrt(std::max(lambda, 0.0)) / (2.0 * std::numbers::pi);
}

// K − σM and its LDLᵀ. The pattern of K − σM does not depend on σ: one
// symbolic analysis (fill-reducing ordering), then one numeric factorisation
// per shift, reused for every solve at that shift (eq. 2.6a).
class ShiftedPencil {
 public:
  ShiftedPencil(const Sparse& stiffness, const Sparse& mass) : mass_(mass) {
    // K and M on their union pattern (explicit zeros kept), upper triangles.
    k_upper_ = Sparse(stiffness + 0.0 * mass).triangularView<Eigen::Upper>();
    m_upper_ = Sparse(0.0 * stiffness + mass).triangularView<Eigen::Upper>();
    k_upper_.makeCompressed();
    m_upper_.makeCompressed();
    values_.resize(k_upper_.nonZeros());
    mass_.makeCompressed();

    cholmod_start(&common_);
    common_.supernodal = CHOLMOD_SIMPLICIAL;  // LDLᵀ without pivoting: indefinite K − σM, D gives the inertia
    common_.final_ll = false;
    common_.print = 0;  // failures are reported by NumericalError
    shifted_.nrow = shifted_.ncol = static_cast<size_t>(k_upper_.rows());
    shifted_.nzmax = static_cast<size_t>(k_upper_.nonZeros());
    shifted_.p = k_upper_.outerIndexPtr();
    shifted_.i = k_upper_.innerIndexPtr();
    shifted_.nz = nullptr;
    shifted_.x = values_.data();
    shifted_.z = nullptr;
    shifted_.stype = 1;  // upper triangle stored
    shifted_.itype = CHOLMOD_INT;
    shifted_.xtype = CHOLMOD_REAL;
    shifted_.dtype = CHOLMOD_DOUBLE;
    shifted_.sorted = 1;
    shifted_.packed = 1;
    factor_ = cholmod_analyze(&shifted_, &common_);
    rhs_ = cholmod_allocate_dense(shifted_.nrow, 1, shifted_.nrow, CHOLMOD_REAL, &common_);
    if (factor_ == nullptr || rhs_ == nullptr) {
      release();
      throw NumericalError("slicing eigensolver: CHOLMOD analysis of K - sigma M failed (out of memory?)");
    }
  }
  ~ShiftedPencil() { release(); }
  ShiftedPencil(const ShiftedPencil&) = delete;
  ShiftedPencil& operator=(const ShiftedPencil&) = delete;

  Eigen::Index size() const { return k_upper_.rows(); }
  double shift() const { return sigma_; }

  // LDLᵀ = P(K − σM)Pᵀ; NumericalError for a zero pivot (σ an eigenvalue to round-off).
  void factorize(double sigma) {
    const double* k = k_upper_.valuePtr();
    const double* m = m_upper_.valuePtr();
    for (size_t e = 0; e < values_.size(); ++e) values_[e] = k[e] - sigma * m[e];
    sigma_ = sigma;
    const int ok = cholmod_factorize(&shifted_, factor_, &common_);
    if (!ok || common_.status != CHOLMOD_OK || factor_->minor < factor_->n || factor_->is_ll ||
        factor_->is_super) {
      throw NumericalError(log::cat("slicing eigensolver: LDLT of K - sigma M failed at sigma = ", sigma,
                                    " (", hz(sigma), " Hz; CHOLMOD status ", common_.status,
                                    "): sigma is an eigenvalue to round-off"));
    }
  }

  // Negative entries of D = the eigenvalues below σ (eq. 2.6b).
  Eigen::Index negative_pivots() const {
    const int* column_start = static_cast<const int*>(factor_->p);
    const double* l = static_cast<const double*>(factor_->x);
    Eigen::Index negative = 0;  // simplicial LDLᵀ keeps D(j) as the first entry of column j
    for (size_t j = 0; j < factor_->n; ++j) negative += l[column_start[j]] < 0.0;
    return negative;
  }

  // Solves since construction (the cost report).
  long long solves() const { return solves_; }

  // y = (K − σM)⁻¹ x
  void solve(const double* x, double* y) {
    ++solves_;
    std::copy(x, x + size(), static_cast<double*>(rhs_->x));
    if (!cholmod_solve2(CHOLMOD_A, factor_, rhs_, nullptr, &solution_, nullptr, &work_y_, &work_e_,
                        &common_)) {
      throw NumericalError("slicing eigensolver: CHOLMOD solve failed");
    }
    const double* s = static_cast<const double*>(solution_->x);
    std::copy(s, s + size(), y);
  }

  // y = M x
  void multiply_mass(const double* x, double* y) const {
    Eigen::Map<Eigen::VectorXd>(y, size()).noalias() = mass_ * Eigen::Map<const Eigen::VectorXd>(x, size());
  }

 private:
  void release() {
    cholmod_free_factor(&factor_, &common_);
    cholmod_free_dense(&rhs_, &common_);
    cholmod_free_dense(&solution_, &common_);
    cholmod_free_dense(&work_y_, &common_);
    cholmod_free_dense(&work_e_, &common_);
    cholmod_finish(&common_);
  }

  Sparse mass_, k_upper_, m_upper_;
  std::vector<double> values_;  // K − σM on the pattern of k_upper_
  double sigma_ = 0.0;
  long long solves_ = 0;
  cholmod_common common_{};
  cholmod_sparse shifted_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense *rhs_ = nullptr, *solution_ = nullptr, *work_y_ = nullptr, *work_e_ = nullptr;
};

// Eigenpairs (λ, φ), λ ascending, φ M-orthonormal.
struct Pairs {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd vectors;
};

// The `nev` eigenvalues nearest the pencil's shift σ: ARPACK dsaupd/dseupd in
// shift-invert mode (mode 3), OP = (K − σM)⁻¹M, largest |1/(λ − σ)| (eq. 2.6c).
Pairs nearest_eigenpairs(ShiftedPencil& pencil, a_int nev) {
  const a_int n = static_cast<a_int>(pencil.size());
  const a_int ncv = std::min<a_int>(n, 2 * nev + 20);
  const a_int lworkl = ncv * (ncv + 8);
  std::vector<double> resid(n), v(static_cast<size_t>(n) * ncv), workd(3 * static_cast<size_t>(n)),
      workl(lworkl), mx(n);
  a_int iparam[11] = {}, ipntr[14] = {};
  iparam[0] = 1;    // exact shifts
  iparam[2] = 500;  // restarts
  iparam[6] = 3;    // shift-invert, generalised
  a_int ido = 0, info = 0;
  const double tol = 0.0;  // machine precision
  for (;;) {
    dsaupd_c(&ido, "G", n, "LM", nev, tol, resid.data(), ncv, v.data(), n, iparam, ipntr, workd.data(),
             workl.data(), lworkl, &info);
    double* x = workd.data() + ipntr[0] - 1;
    double* y = workd.data() + ipntr[1] - 1;
    if (ido == -1) {  // y = OP x
      pencil.multiply_mass(x, mx.data());
      pencil.solve(mx.data(), y);
    } else if (ido == 1) {  // y = OP x with M x given
      pencil.solve(workd.data() + ipntr[2] - 1, y);
    } else if (ido == 2) {  // y = M x
      pencil.multiply_mass(x, y);
    } else {
      break;
    }
  }
  if (info < 0) throw NumericalError(log::cat("slicing eigensolver: ARPACK dsaupd failed, info = ", info));
  // info = 1 (restart limit): the converged pairs are usable, the slice check decides.
  std::vector<a_int> select(ncv);
  Eigen::VectorXd lambda(nev);
  Eigen::MatrixXd vectors(n, nev);
  dseupd_c(1, "A", select.data(), lambda.data(), vectors.data(), n, pencil.shift(), "G", n, "LM", nev, tol,
           resid.data(), ncv, v.data(), n, iparam, ipntr, workd.data(), workl.data(), lworkl, &info);
  if (info != 0) throw NumericalError(log::cat("slicing eigensolver: ARPACK dseupd failed, info = ", info));
  const Eigen::Index converged = iparam[4];
  std::vector<Eigen::Index> order(converged);
  for (Eigen::Index r = 0; r < converged; ++r) order[r] = r;
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return lambda(a) < lambda(b); });
  Pairs pairs{Eigen::VectorXd(converged), Eigen::MatrixXd(n, converged)};
  for (Eigen::Index r = 0; r < converged; ++r) {
    pairs.lambda(r) = lambda(order[r]);
    pairs.vectors.col(r) = vectors.col(order[r]);
  }
  return pairs;
}

// One slice (lower, upper] of the spectrum, its modes and the inertia count below `upper`.
struct Slice {
  double lower = 0.0, upper = 0.0;
  Eigen::Index count_below_upper = 0;
  Pairs modes;
  Eigen::VectorXd found_above;  // eigenvalues found beyond `upper`, ascending: where the next slice lies
};

// Shift of the next slice: in the middle of its ~target modes, i.e. at the
// (target/2)-th eigenvalue above the boundary when the last solve reached it,
// else extrapolated from the density of those it did find (eq. 2.6c).
double next_shift(const Slice& slice, Eigen::Index target) {
  const Eigen::VectorXd& above = slice.found_above;
  const Eigen::Index half = target / 2;
  if (above.size() > half) return 0.5 * (above(half - 1) + above(half));
  const double top = above.size() ? above(above.size() - 1) : 2.0 * slice.upper - std::max(slice.lower, 0.0);
  const Eigen::Index known = above.size() ? above.size() : slice.modes.lambda.size();
  return slice.upper +
         0.5 * static_cast<double>(target) * (top - slice.upper) / std::max<Eigen::Index>(known, 1);
}

// Upper slice boundary: the midpoint of the widest relative gap among the
// highest found eigenvalues (never inside a cluster: exact pairs stay in one
// slice), or a gap just above the last wanted eigenvalue when that is reached:
// λ ≥ `stop`, or the `remaining`-th above `lower` (0: no count) (eq. 2.6d).
// `found` ascending, all eigenvalues in (lower, found.back()) found; -1 when no
// gap lies above `lower`.
double upper_boundary(const Eigen::VectorXd& found, double lower, double stop, Eigen::Index remaining,
                      double lambda_scale) {
  const Eigen::Index last = found.size() - 1;
  Eigen::Index first = 0;
  while (first < last && found(first) <= lower) ++first;
  if (first >= last) return -1.0;
  if (remaining > 0 && first + remaining - 1 < last) stop = std::min(stop, found(first + remaining - 1));
  Eigen::Index begin = first + (last - first) * 7 / 10, end = last;  // gaps (k, k+1), k in [begin, end)
  for (Eigen::Index k = first; k < last; ++k) {
    if (found(k) >= stop) {
      begin = k;
      end = std::min(last, k + 10);
      break;
    }
  }
  Eigen::Index widest = begin;
  double widest_gap = -1.0;
  for (Eigen::Index k = begin; k < end; ++k) {
    const double gap = (found(k + 1) - found(k)) / std::max(std::abs(found(k + 1)), 1e-10 * lambda_scale);
    if (gap > widest_gap) widest_gap = gap, widest = k;
  }
  return 0.5 * (found(widest) + found(widest + 1));
}

// Modes of the slice above `lower` (inertia `count_lower`) from the pencil
// factorised at its shift: grows nev until the nearest-to-σ set reaches down to
// `lower` (eq. 2.6c), picks the upper boundary, counts the inertia there and
// retries once with twice the nev when the count disagrees (eq. 2.6d).
Slice solve_slice(ShiftedPencil& pencil, double lower, Eigen::Index count_lower, Eigen::Index nev,
                  double stop, Eigen::Index remaining, double lambda_scale, int index, bool sabotage) {
  const double sigma = pencil.shift();
  const Eigen::Index n = pencil.size();
  Slice slice;
  for (int attempt = 0; attempt < 2; ++attempt) {
    Pairs found;
    double upper = -1.0;
    for (;;) {
      nev = std::min(nev, n - 1);
      found = nearest_eigenpairs(pencil, static_cast<a_int>(nev));
      const double reach = found.lambda.size() ? (found.lambda.array() - sigma).abs().maxCoeff() : 0.0;
      if (found.lambda.size() == nev) {
        upper = sigma - reach <= lower ? upper_boundary(found.lambda, lower, stop, remaining, lambda_scale)
                                       : -1.0;
        if (upper > lower || nev == n - 1) break;
      }
      if (nev == n - 1) break;
      nev = nev * 3 / 2;  // not converged or not reaching down to `lower`: a larger Krylov basis
    }
    if (upper <= lower) {
      upper = found.lambda.size()
                  ? found.lambda(found.lambda.size() - 1) * (1.0 + 1e-8) + 1e-10 * lambda_scale
                  : lower + lambda_scale;  // n − 1 modes found: all but the top
    }
    auto in_slice = (found.lambda.array() > lower && found.lambda.array() < upper).eval();
    if (sabotage) {  // test hook: lose the in-slice mode nearest the shift
      Eigen::Index nearest = 0;
      in_slice.select((found.lambda.array() - sigma).abs(), std::numeric_limits<double>::infinity())
          .minCoeff(&nearest);
      in_slice(nearest) = false;
    }
    const Eigen::Index count = in_slice.count();
    pencil.factorize(upper);
    slice.count_below_upper = pencil.negative_pivots();
    slice.lower = lower;
    slice.upper = upper;
    if (slice.count_below_upper - count_lower == count) {
      slice.modes = {Eigen::VectorXd(count), Eigen::MatrixXd(n, count)};
      for (Eigen::Index r = 0, c = 0; r < found.lambda.size(); ++r) {
        if (!in_slice(r)) continue;
        slice.modes.lambda(c) = found.lambda(r);
        slice.modes.vectors.col(c++) = found.vectors.col(r);
      }
      const auto above = (found.lambda.array() > upper).eval();
      slice.found_above.resize(above.count());
      for (Eigen::Index r = 0, c = 0; r < found.lambda.size(); ++r) {
        if (above(r)) slice.found_above(c++) = found.lambda(r);
      }
      return slice;
    }
    if (attempt == 0) {
      log::warn("slice ", index + 1, " [", hz(lower), ", ", hz(upper), "] Hz: ", count,
                " modes found, inertia ", slice.count_below_upper - count_lower,
                "; retrying with nev = ", 2 * nev);
      nev *= 2;
      pencil.factorize(sigma);
    } else {
      throw NumericalError(log::cat("slicing eigensolver: slice ", index + 1, " [", hz(lower), ", ",
                                    hz(upper), "] Hz: ", count, " modes found but the inertia count is ",
                                    slice.count_below_upper - count_lower, " (a mode was missed)"));
    }
  }
  return slice;  // not reached
}

// M-orthonormalises the vectors of each cluster of (numerically) repeated
// eigenvalues by two passes of Cholesky–QR in the M inner product (eq. 2.6f):
// Lanczos only separates a repeated eigenvalue's vectors to the accuracy
// of the Ritz values, the cyclic rail's pairs need it exactly.
void orthonormalise_clusters(const Sparse& mass, Pairs& modes, double lambda_scale) {
  const Eigen::Index m = modes.lambda.size();
  for (Eigen::Index begin = 0, end; begin < m; begin = end) {
    end = begin + 1;
    while (end < m && modes.lambda(end) - modes.lambda(end - 1) <=
                          1e-6 * std::max(std::abs(modes.lambda(end)), 1e-10 * lambda_scale)) {
      ++end;
    }
    auto block = modes.vectors.middleCols(begin, end - begin);
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::MatrixXd gram = block.transpose() * (mass * block);
      const Eigen::LLT<Eigen::MatrixXd> cholesky(gram);
      if (cholesky.info() != Eigen::Success) {
        throw NumericalError(log::cat("slicing eigensolver: the modes of the cluster at ",
                                      hz(modes.lambda(begin)), " Hz are linearly dependent"));
      }
      block = cholesky.matrixU().solve<Eigen::OnTheRight>(Eigen::MatrixXd(block));
    }
  }
}

void validate(const Sparse& stiffness, const Sparse& mass, const ModeSelection& selection) {
  if (stiffness.rows() != stiffness.cols() || mass.rows() != mass.cols() || stiffness.rows() != mass.rows()) {
    throw InputError("slicing eigensolver: K and M must be square and of one size");
  }
  require_symmetric(stiffness, "slicing eigensolver", "stiffness");
  require_symmetric(mass, "slicing eigensolver", "mass");
  if (selection.count.has_value() == selection.max_frequency_hz.has_value()) {
    throw InputError("mode selection: give exactly one of a mode count and a maximum frequency");
  }
  if (selection.count && (*selection.count < 1 || *selection.count >= stiffness.rows())) {
    throw InputError(log::cat("mode selection: ", *selection.count,
                              " modes requested, the slicing solver gives ", "at most ", stiffness.rows() - 1,
                              " of ", stiffness.rows(), " DOFs"));
  }
  if (selection.max_frequency_hz && !(*selection.max_frequency_hz > 0.0)) {
    throw InputError("mode selection: the maximum frequency must be positive");
  }
}

}  // namespace

SlicingEigensolver::SlicingEigensolver(SlicingOptions options) : options_(options) {
  if (options_.modes_per_slice < 1) throw InputError("slicing eigensolver: modes per slice must be positive");
}

EigenPairs SlicingEigensolver::lowest_modes(const Sparse& stiffness, const Sparse& mass,
                                            const ModeSelection& selection) const {
  validate(stiffness, mass, selection);
  const Eigen::Index n = stiffness.rows();
  // ‖K‖/‖M‖ bounds the spectrum: the scale of "small" eigenvalues.
  const double lambda_scale = one_norm(stiffness) / one_norm(mass);
  // λ where the slicing may stop: the requested frequency, or (count) the
  // count-th eigenvalue once found.
  const double lambda_stop = selection.max_frequency_hz
                                 ? std::pow(2.0 * std::numbers::pi * *selection.max_frequency_hz, 2)
                                 : std::numeric_limits<double>::infinity();

  // 1. σ₀ < 0 below every eigenvalue (K − σ₀M is definite even with rigid-body
  //    modes, eq. 2.6e); no eigenvalue below it, or K is indefinite.
  ShiftedPencil pencil(stiffness, mass);
  double lower = -1e-8 * lambda_scale;
  pencil.factorize(lower);
  Eigen::Index count_lower = pencil.negative_pivots();
  if (count_lower != 0) {
    throw NumericalError(log::cat("slicing eigensolver: ", count_lower, " eigenvalues below ", lower,
                                  " (the stiffness matrix is not positive semi-definite)"));
  }

  // 2. Slices (lower, upper], each shift placed from the density of the last slice (eq. 2.6c).
  const Eigen::Index target = options_.modes_per_slice;
  std::vector<Pairs> slices;
  Eigen::Index found_total = 0;
  double sigma = lower;
  Eigen::Index nev = target;
  for (int index = 0;; ++index) {
    const auto start = std::chrono::steady_clock::now();
    const long long solves_before = pencil.solves();
    if (index > 0) pencil.factorize(sigma);
    const Eigen::Index remaining = selection.count ? *selection.count - found_total : 0;
    const Slice slice = solve_slice(pencil, lower, count_lower, nev, lambda_stop, remaining, lambda_scale,
                                    index, index == options_.sabotage_slice);
    const Eigen::Index count = slice.modes.lambda.size();
    log::info("slice ", index + 1, " [", hz(slice.lower), ", ", hz(slice.upper), "] Hz, shift ", hz(sigma),
              " Hz: ", count, " modes, inertia ", slice.count_below_upper - count_lower, " (",
              pencil.solves() - solves_before, " solves, ",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), " s)");
    found_total += count;
    slices.push_back(slice.modes);
    lower = slice.upper;
    count_lower = slice.count_below_upper;
    const bool done = selection.count ? found_total >= *selection.count : lower > lambda_stop;
    if (done || count_lower >= n - 1) break;
    // Its nearest ~1.25 target eigenvalues reach down past the boundary.
    sigma = next_shift(slice, target);
    nev = target * 5 / 4 + 10;
  }

  // 3. Merge: the slices are disjoint, ascending intervals, so every mode is
  //    taken once; M-orthonormalise the clusters (eq. 2.6f) and select.
  //    Each slice's vectors are made M-orthogonal to the previous slice's
  //    (their coupling ~ residual / gap is largest across a boundary).
  Pairs all{Eigen::VectorXd(found_total), Eigen::MatrixXd(n, found_total)};
  Eigen::Index offset = 0, previous = 0;
  for (const Pairs& s : slices) {
    const Eigen::Index size = s.lambda.size();
    all.lambda.segment(offset, size) = s.lambda;
    auto block = all.vectors.middleCols(offset, size);
    block = s.vectors;
    const auto before = all.vectors.middleCols(offset - previous, previous);
    if (previous > 0) block -= before * (before.transpose() * (mass * block));
    offset += size;
    previous = size;
  }
  slices.clear();
  orthonormalise_clusters(mass, all, lambda_scale);
  const Eigen::Index m = selection.count ? *selection.count : (all.lambda.array() <= lambda_stop).count();
  if (m == 0) {
    throw InputError(log::cat("mode selection: no mode below ", *selection.max_frequency_hz, " Hz"));
  }
  if (m > found_total) {
    throw NumericalError(log::cat("slicing eigensolver: ", found_total, " modes found, ", m, " requested"));
  }
  return {all.lambda.head(m).cwiseMax(0.0).cwiseSqrt(), all.vectors.leftCols(m)};
}

Eigen::Index count_eigenvalues_below(const Sparse& stiffness, const Sparse& mass, double sigma) {
  ShiftedPencil pencil(stiffness, mass);
  pencil.factorize(sigma);
  return pencil.negative_pivots();
}

}  // namespace railmodal::modal
