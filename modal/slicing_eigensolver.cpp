#include "modal/slicing_eigensolver.hpp"

#include <arpack/arpack.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "modal/block_lanczos.hpp"
#include "modal/eigensolver.hpp"
#include "modal/shifted_pencil.hpp"

namespace railmodal::modal {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

// The `nev` eigenvalues nearest the pencil's shift σ: ARPACK dsaupd/dseupd in
// shift-invert mode (mode 3), OP = (K − σM)⁻¹M, largest |θ| = 1/|λ − σ| ("LM";
// eq. 2.6c). Two-sided runs take fewer solves per mode than one-sided ones
// ("LM", largest θ > 0): 4.3 against 7.0 for 500 modes of a 36k-DOF rail.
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
  // Ritz estimates below tol |θ| bound each pair's backward error by ~tol: 1e-12 is four orders inside
  // the 1e-8 acceptance and takes half the solves of tol = ε (quick rail, 200 modes: 783 vs 1774).
  const double tol = 1e-12;
  for (;;) {
    dsaupd_c(&ido, "G", n, "LM", nev, tol, resid.data(), ncv, v.data(), n, iparam, ipntr, workd.data(),
             workl.data(), lworkl, &info);
    double* x = workd.data() + ipntr[0] - 1;
    double* y = workd.data() + ipntr[1] - 1;
    if (ido == -1) {  // y = OP x
      pencil.multiply_mass(x, y);
      pencil.solve(y, 1);
    } else if (ido == 1) {  // y = OP x with M x given
      const double* mass_x = workd.data() + ipntr[2] - 1;
      std::copy(mass_x, mass_x + n, y);
      pencil.solve(y, 1);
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

// The backend of a run: the nev eigenpairs nearest the pencil's shift (eq. 2.6c or 2.6g); the block Lanczos
// grows nev in place until they reach down to the given λ, if one is given; ARPACK ignores it.
using NearestPairs = std::function<Pairs(ShiftedPencil&, Eigen::Index, std::optional<double>)>;

// The backend the options name.
NearestPairs nearest_pairs(const SlicingOptions& options, const Sparse& mass) {
  return [&options, &mass](ShiftedPencil& shifted, Eigen::Index nev, std::optional<double> reach_down_to) {
    if (options.lanczos == SlicingOptions::Lanczos::arpack) {
      return nearest_eigenpairs(shifted, static_cast<a_int>(nev));
    }
    return block_nearest_eigenpairs(shifted, mass, nev, {.block_size = options.block_size}, reach_down_to);
  };
}

// One Lanczos run at the shift σ: its modes, the interval they cover and the
// inertia count at σ that comes with the factorisation the run used. The nev
// eigenvalues nearest σ are all those within `reach` of it (eq. 2.6c).
struct Run {
  double shift = 0.0;
  Eigen::Index count_below_shift = 0;
  Pairs modes;
  double reach = 0.0;
  double bottom() const { return shift - reach; }
  double top() const { return shift + reach; }
};

// Run at the pencil's current shift. Fewer than nev converged: only those
// nearer than the nearest missing one are proven, take half the nearest.
Run run_at_shift(ShiftedPencil& pencil, Eigen::Index nev, const NearestPairs& nearest,
                 std::optional<double> reach_down_to = std::nullopt) {
  nev = std::min(nev, pencil.size() - 1);
  Run run{pencil.shift(), pencil.negative_pivots(), nearest(pencil, nev, reach_down_to), 0.0};
  if (run.modes.lambda.size() > 0) {
    const Eigen::ArrayXd distance = (run.modes.lambda.array() - run.shift).abs();
    run.reach = run.modes.lambda.size() >= nev ? distance.maxCoeff() : 0.5 * distance.minCoeff();
  }
  return run;
}

// Modes of `run` with λ in (from, to].
Pairs modes_in(const Run& run, double from, double to) {
  const auto inside = (run.modes.lambda.array() > from && run.modes.lambda.array() <= to).eval();
  Pairs pairs{Eigen::VectorXd(inside.count()), Eigen::MatrixXd(run.modes.vectors.rows(), inside.count())};
  for (Eigen::Index r = 0, c = 0; r < inside.size(); ++r) {
    if (!inside(r)) continue;
    pairs.lambda(c) = run.modes.lambda(r);
    pairs.vectors.col(c++) = run.modes.vectors.col(r);
  }
  return pairs;
}

double relative_gap(double below, double above, double lambda_scale) {
  return (above - below) / std::max(std::abs(above), 1e-10 * lambda_scale);
}

// Upper boundary of a slice: the middle of the widest relative gap among the
// highest tenth of the modes a run found above the slice's lower boundary
// (never inside a cluster: the cyclic rail's exact pairs stay in one slice);
// the modes above it are left to the next run. None for fewer than two modes.
std::optional<double> slice_boundary(const Pairs& above, double lambda_scale) {
  const Eigen::VectorXd& lambda = above.lambda;
  const Eigen::Index size = lambda.size();
  if (size < 2) return std::nullopt;
  double widest = -1.0, middle = 0.0;
  for (Eigen::Index k = std::min(size - 2, size * 9 / 10); k + 1 < size; ++k) {
    const double gap = relative_gap(lambda(k), lambda(k + 1), lambda_scale);
    if (gap > widest) widest = gap, middle = 0.5 * (lambda(k) + lambda(k + 1));
  }
  return middle;
}

// The run of the slice above `lower` (inertia `count_lower`): its shift where
// the inertia count puts ~0.45 nev eigenvalues between `lower` and it, first
// guessed from the spacing of the modes just below `lower` (`previous`), then
// corrected from the count (a factorisation is cheaper than a wasted run); nev
// grown until the nearest set reaches down to `lower` (eq. 2.6c).
Run next_run(ShiftedPencil& pencil, double lower, Eigen::Index count_lower, const Pairs& previous,
             Eigen::Index nev, Eigen::Index smallest_run, double lambda_scale, const NearestPairs& nearest) {
  const Eigen::Index size = previous.lambda.size();
  const double spacing = size >= 2 ? (previous.lambda(size - 1) - previous.lambda(size / 2)) /
                                         static_cast<double>(std::max<Eigen::Index>(size - 1 - size / 2, 1))
                                   : 1e-6 * lambda_scale;
  const double target = 0.45 * static_cast<double>(nev);
  double distance = std::max(target * spacing, 1e-9 * lambda_scale);
  Eigen::Index below = 0;
  for (int placement = 0; placement < 3; ++placement) {
    pencil.factorize(lower + distance);
    below = pencil.negative_pivots() - count_lower;
    if (below >= 0.25 * nev && below <= 0.65 * nev) break;
    distance *= target / static_cast<double>(std::max<Eigen::Index>(below, 1));
  }
  // Sized by the count, so that the nearest set reaches just below `lower` (about half of it lies below σ):
  // a run of nev with 0.25 nev below σ found as many again below `lower`, modes of the last slice (paper
  // rail: 47 of a run's 100). At least `smallest_run`.
  Eigen::Index run_nev =
      std::max(smallest_run, static_cast<Eigen::Index>(std::ceil(static_cast<double>(below) / 0.45)));
  Run run = run_at_shift(pencil, run_nev, nearest, lower);
  for (int growth = 0; growth < 3 && run.bottom() > lower && run_nev < pencil.size() - 1; ++growth) {
    run_nev = run_nev * 3 / 2;
    run = run_at_shift(pencil, run_nev, nearest);
  }
  return run;
}

// The last run of a sweep to λ_stop, once the N_stop − N(lower) eigenvalues left below it are at most
// 2 nev (eq. 2.6c; the spacing-based placement of next_run overshoots λ_stop where the density jumps): the
// shift in the middle of [lower, λ_top], λ_top just above λ_stop with at least one eigenvalue in (λ_stop,
// λ_top] (so the closing boundary finds a gap above the last wanted mode), nev the inertia count of the
// interval, whose eigenvalues are then exactly the nev nearest the shift.
Run closing_run(ShiftedPencil& pencil, double lower, Eigen::Index count_lower, double lambda_stop,
                Eigen::Index count_stop, const NearestPairs& nearest) {
  double margin = 0.02 * (lambda_stop - lower);
  Eigen::Index count_top = count_stop;
  for (int widening = 0; count_top == count_stop && count_top < pencil.size(); ++widening) {
    if (widening > 0) margin *= 2.0;
    pencil.factorize(lambda_stop + margin);
    count_top = pencil.negative_pivots();
  }
  pencil.factorize(0.5 * (lower + lambda_stop + margin));
  return run_at_shift(pencil, count_top - count_lower, nearest);
}

// A boundary just above the `wanted` lowest of the modes a run found beyond
// its shift: the middle of the widest relative gap after the wanted-th among
// the points σ, λ_1, λ_2, … (the next ten gaps; never inside a cluster); none
// when the run found no mode beyond the wanted ones.
std::optional<double> closing_boundary(double shift, const Pairs& above, Eigen::Index wanted,
                                       double lambda_scale) {
  const Eigen::Index size = above.lambda.size();
  if (wanted < 0 || wanted >= size) return std::nullopt;
  auto point = [&](Eigen::Index k) { return k == 0 ? shift : above.lambda(k - 1); };
  double widest_gap = -1.0, middle = shift;
  for (Eigen::Index k = wanted; k < std::min(size, wanted + 10); ++k) {
    const double gap = relative_gap(point(k), point(k + 1), lambda_scale);
    if (gap > widest_gap) widest_gap = gap, middle = 0.5 * (point(k) + point(k + 1));
  }
  return middle;
}

}  // namespace

void require_sliceable(const Sparse& stiffness, const Sparse& mass, const ModeSelection& selection) {
  if (stiffness.rows() != stiffness.cols() || mass.rows() != mass.cols() || stiffness.rows() != mass.rows()) {
    throw InputError("slicing eigensolver: K and M must be square and of one size");
  }
  require_symmetric(stiffness, "slicing eigensolver", "stiffness");
  require_symmetric(mass, "slicing eigensolver", "mass");
  validate(selection, stiffness.rows() - 1, stiffness.rows());  // shift-invert: at most n − 1 pairs
}

SlicingEigensolver::SlicingEigensolver(SlicingOptions options) : options_(options) {
  if (options_.modes_per_slice < 1) throw InputError("slicing eigensolver: modes per slice must be positive");
  if (options_.block_size < 1) throw InputError("slicing eigensolver: the block size must be positive");
}

EigenPairs SlicingEigensolver::lowest_modes(const Sparse& stiffness, const Sparse& mass,
                                            const ModeSelection& selection) const {
  require_sliceable(stiffness, mass, selection);
  const Eigen::Index n = stiffness.rows();
  // ‖K‖/‖M‖ bounds the spectrum: the scale of "small" eigenvalues.
  const double lambda_scale = one_norm(stiffness) / one_norm(mass);
  const double lambda_stop = selection.max_frequency_hz
                                 ? std::pow(2.0 * std::numbers::pi * *selection.max_frequency_hz, 2)
                                 : std::numeric_limits<double>::infinity();
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  // 1. σ₀ < 0 below every eigenvalue (K − σ₀M is definite even with rigid-body
  //    modes, eq. 2.6e); an eigenvalue below it means K is indefinite.
  ShiftedPencil pencil(stiffness, mass);
  const NearestPairs nearest = nearest_pairs(options_, mass);
  // A frequency limit's inertia count N_stop: the size of the last run (closing_run).
  std::optional<Eigen::Index> count_stop = selection.count_below_max_frequency;
  if (std::isfinite(lambda_stop) && !count_stop) {
    pencil.factorize(lambda_stop);
    count_stop = pencil.negative_pivots();
  }
  pencil.factorize(-1e-8 * lambda_scale);
  if (pencil.negative_pivots() != 0) {
    throw NumericalError(log::cat("slicing eigensolver: ", pencil.negative_pivots(), " eigenvalues below ",
                                  pencil.shift(), " (the stiffness matrix is not positive semi-definite)"));
  }

  // 2. Slices (b_k, b_k+1]: run k at a shift above b_k finds the modes around
  //    it; b_k+1 goes in a gap near the top of them, or just above the last
  //    wanted mode (closing); the factorisation at b_k+1 counts the slice's
  //    eigenvalues. A count that differs from the modes found is retried once
  //    with twice the nev, then a NumericalError (eqs. 2.6c–2.6d).
  const Eigen::Index nev = options_.modes_per_slice;
  // The smallest run after the first: half a slice, so that its modes pay for its factorisations, and four
  // blocks of the block Lanczos (measured: runs of 12 modes in five blocks left a 1896-DOF rail's modes at
  // up to 217 round-off floors of ρ, at least four blocks at 18; tests/modal/rail_modes_test.cpp).
  const Eigen::Index smallest_run = std::max(nev / 2, 4 * options_.block_size);
  // The first run: nev modes, or all those wanted and a margin (a gap above the last one for the closing
  // boundary) when they are at most 3/2 nev: a last slice of the few left over would cost two or three
  // factorisations more (paper wheelset, 207 modes a class at 200 per slice: 183 + 24 modes, the second
  // slice 58 and 101 s).
  const std::optional<Eigen::Index> wanted_in_all = selection.count ? selection.count : count_stop;
  const Eigen::Index first_run =
      wanted_in_all && 2 * *wanted_in_all <= 3 * nev
          ? std::min(n - 1, std::max(*wanted_in_all + std::max(options_.block_size, *wanted_in_all / 10),
                                     4 * options_.block_size))
          : nev;
  double lower = pencil.shift();
  Eigen::Index count_lower = 0;
  Run run = run_at_shift(pencil, first_run, nearest);
  // Zero-frequency modes (rigid-body, λ ≤ λ₀ = 1e-10 ‖K‖₁/‖M‖₁: eq. 2.7d) are the nearest to σ₀: their
  // θ = 1/|σ₀| dwarf the flexible modes' and the solves' forward error along them (~ε κ(K − σ₀M) θ_max)
  // holds the flexible Ritz vectors at ρ ~ 1e-8; and they take part of the run's nev. Once a run has found a
  // mode beyond them (so all of them), the first run is repeated at σ₁ = −λ_f, λ_f the lowest flexible λ
  // found (K − σ₁M positive definite, the zero and the low flexible θ within a factor 2), with nev more
  // than the zero modes (eq. 2.6e).
  const double lambda_zero = kZeroEigenvalue * lambda_scale;
  for (Eigen::Index first_nev = first_run;;) {
    const Eigen::ArrayXd& found_lambda = run.modes.lambda.array();
    const Eigen::Index zeros = (found_lambda <= lambda_zero).count();
    if (zeros == 0) break;
    if (zeros < found_lambda.size()) {
      const double lowest_flexible =
          (found_lambda > lambda_zero).select(found_lambda, lambda_scale).minCoeff();
      pencil.factorize(std::min(lower, -lowest_flexible));
      log::info("slicing: ", zeros, " zero-frequency modes; the first run repeated at ", pencil.shift(),
                " rad^2/s^2 with nev = ", zeros + first_run);
      run = run_at_shift(pencil, zeros + first_run, nearest);
      break;
    }
    if (first_nev >= n - 1) break;
    first_nev = 2 * first_nev + nev;
    run = run_at_shift(pencil, first_nev, nearest);
  }
  std::vector<Pairs> slices;
  Eigen::Index found = 0;
  long long solves_mark = 0;
  double time_mark = 0.0;  // the first run counts in slice 1
  for (int index = 0, attempt = 0;;) {
    const Pairs above = modes_in(run, lower, run.top());
    // Never a boundary among the zero-frequency modes, whose λ are round-off (a count there is ill-posed,
    // a factorisation singular): a count of modes inside them takes them all.
    const Eigen::Index zeros = (above.lambda.array() <= lambda_zero).count();
    const Eigen::Index wanted = std::max(
        zeros, selection.count ? *selection.count - found : (above.lambda.array() <= lambda_stop).count());
    const bool closing = wanted < above.lambda.size();
    const std::optional<double> upper =
        closing ? closing_boundary(lower, above, wanted, lambda_scale)
                : slice_boundary(modes_in(run, std::max(lower, lambda_zero), run.top()), lambda_scale);
    Pairs slice;
    Eigen::Index inertia = -1;
    if (upper) {
      pencil.factorize(*upper);
      inertia = pencil.negative_pivots() - count_lower;
      slice = modes_in(run, lower, *upper);
      if (index == options_.sabotage_slice && slice.lambda.size() > 0) {  // test hook: lose a mode
        slice = {slice.lambda.head(slice.lambda.size() - 1), slice.vectors.leftCols(slice.lambda.size() - 1)};
      }
    }
    const Eigen::Index count = slice.lambda.size();
    if (count != inertia) {
      const std::string where = log::cat("slice ", index + 1, " [", eigenvalue_hz(lower), ", ",
                                         eigenvalue_hz(upper.value_or(0.0)), "] Hz: ", count, " modes found");
      if (attempt++ > 0) {
        throw NumericalError(log::cat("slicing eigensolver: ", where, " but the inertia count is ", inertia,
                                      " (a mode was missed)"));
      }
      log::warn(where, ", inertia ", inertia, "; retrying with nev = ", 2 * run.modes.lambda.size());
      pencil.factorize(run.shift);
      run = run_at_shift(pencil, 2 * std::max<Eigen::Index>(run.modes.lambda.size(), nev), nearest);
      continue;
    }
    log::info("slice ", index + 1, " [", eigenvalue_hz(lower), ", ", eigenvalue_hz(*upper), "] Hz, shift ",
              eigenvalue_hz(run.shift), " Hz: ", count, " of the run's ", run.modes.lambda.size(),
              " modes, inertia ", inertia, " (", pencil.solves() - solves_mark, " solves, ",
              seconds() - time_mark, " s)");
    solves_mark = pencil.solves(), time_mark = seconds();
    slices.push_back(std::move(slice));
    found += count;
    if (closing || pencil.negative_pivots() >= n - 1) break;
    lower = *upper;
    count_lower = pencil.negative_pivots();
    run = count_stop && *count_stop - count_lower <= 2 * nev
              ? closing_run(pencil, lower, count_lower, lambda_stop, *count_stop, nearest)
              : next_run(pencil, lower, count_lower, slices.back(), nev, smallest_run, lambda_scale, nearest);
    ++index, attempt = 0;
  }
  log::info("slicing: ", found, " modes in ", slices.size(), " slices, ", pencil.factorizations(),
            " factorisations (", pencil.factorization_seconds(), " s), ", pencil.solves(), " solves (",
            static_cast<double>(pencil.solves()) / found, " per mode, ", pencil.solve_seconds(),
            " s), factor ", pencil.factor_entries() * 8e-9, " GB, ", seconds(), " s");

  // 3. Merge: the slices are disjoint, ascending intervals, so every mode is
  //    taken once; select, then M-orthonormalise the selection in ascending λ
  //    (eq. 2.6f): modes of separate runs are M-orthogonal only to ~ residual /
  //    gap, and Lanczos separates a repeated eigenvalue's vectors (the cyclic
  //    rail's exact pairs) only to the accuracy of the Ritz values.
  Eigen::Index m = selection.count.value_or(0);
  if (!selection.count) {
    for (const Pairs& slice : slices) m += (slice.lambda.array() <= lambda_stop).count();
  }
  if (m == 0) {
    throw InputError(log::cat("mode selection: no mode below ", *selection.max_frequency_hz, " Hz"));
  }
  if (m > found) {
    throw NumericalError(log::cat("slicing eigensolver: ", found, " modes found, ", m, " requested"));
  }
  Pairs all{Eigen::VectorXd(m), Eigen::MatrixXd(n, m)};
  Eigen::Index offset = 0;
  for (Pairs& slice : slices) {
    const Eigen::Index size = std::min(slice.lambda.size(), m - offset);
    all.lambda.segment(offset, size) = slice.lambda.head(size);
    all.vectors.middleCols(offset, size) = slice.vectors.leftCols(size);
    slice = Pairs{};  // one copy of the modes at a time
    offset += size;
  }
  m_orthonormalise_ascending(mass, all.vectors);
  return {all.lambda.head(m).cwiseMax(0.0).cwiseSqrt(), std::move(all.vectors)};
}

Pairs slice_modes(ShiftedPencil& pencil, const Sparse& mass, double lower, Eigen::Index count_lower,
                  double upper, Eigen::Index count_upper, double lambda_scale,
                  const SlicingOptions& options) {
  const Eigen::Index count = count_upper - count_lower;
  if (count == 0) return {Eigen::VectorXd(0), Eigen::MatrixXd(pencil.size(), 0)};
  const NearestPairs nearest = nearest_pairs(options, mass);
  // The first slice's shift at its lower end σ₀ < 0 (eq. 2.6e), as the sweep's first run: a Ritz value's
  // error is ~ tol |λ − σ|, relative to λ at most tol (λ − σ₀)/λ ≈ tol (the lowest modes at ~ tol (b/λ₁)
  // from the middle: 2e-9 on the 1896-DOF rail). Every other slice's in the middle: a nearest set reaching
  // down to `lower` reaches up to `upper` (eq. 2.6c), and (λ − σ)/λ < 1 in it.
  const bool first = lower <= 0.0;
  double shift = first ? lower : 0.5 * (lower + upper);
  // The slice and the modes nearer than its far end outside it (a fifth more where the density varies
  // little across the slice); at least four blocks, as for the sweep's runs.
  Eigen::Index nev = std::max(count + count / 5 + options.block_size, 4 * options.block_size);
  pencil.factorize(shift);
  auto covering_run = [&] {
    Run run = run_at_shift(pencil, nev, nearest, first ? std::nullopt : std::optional<double>(lower));
    for (int growth = 0; growth < 3 && (run.bottom() > lower || run.top() < upper) && nev < pencil.size() - 1;
         ++growth) {
      nev = nev * 3 / 2;
      run = run_at_shift(pencil, nev, nearest);
    }
    return run;
  };
  Run run = covering_run();
  // Zero-frequency modes nearest σ₀ hold the flexible ones' Ritz vectors at ρ ~ 1e-8: once the run has
  // found them all, it is repeated at σ₁ = −λ_f, λ_f the lowest flexible λ found (as the sweep's first run).
  const Eigen::ArrayXd& found_lambda = run.modes.lambda.array();
  const double lambda_zero = kZeroEigenvalue * lambda_scale;
  if (first && (found_lambda <= lambda_zero).any() && (found_lambda > lambda_zero).any()) {
    shift = std::min(lower, -(found_lambda > lambda_zero).select(found_lambda, lambda_scale).minCoeff());
    pencil.factorize(shift);
    run = covering_run();
  }
  for (int attempt = 0;; ++attempt) {
    Pairs slice = modes_in(run, lower, upper);
    if (slice.lambda.size() == count) return slice;
    const std::string where = log::cat("slice [", eigenvalue_hz(lower), ", ", eigenvalue_hz(upper),
                                       "] Hz: ", slice.lambda.size(), " modes found");
    if (attempt > 0) {
      throw NumericalError(log::cat("slicing eigensolver: ", where, " but the inertia count is ", count,
                                    " (a mode was missed)"));
    }
    nev = 2 * std::max<Eigen::Index>(nev, run.modes.lambda.size());
    log::warn(where, ", inertia ", count, "; retrying with nev = ", nev);
    run = covering_run();
  }
}

Eigen::Index count_eigenvalues_below(const Sparse& stiffness, const Sparse& mass, double sigma) {
  ShiftedPencil pencil(stiffness, mass);
  pencil.factorize(sigma);
  return pencil.negative_pivots();
}

}  // namespace railmodal::modal
