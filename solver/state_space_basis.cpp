#include "solver/state_space_basis.hpp"

#include <lapacke.h>

#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::solver {
namespace {

using Eigen::ArrayXd;
using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;
using Complex = std::complex<double>;

constexpr double eps = std::numeric_limits<double>::epsilon();
constexpr std::uint64_t probe_seed = 20240611;  // random probes are reproducible
constexpr Index oversampling = 4;               // extra probes for the block basis (4.11)
constexpr Index residual_probes = 4;
constexpr int power_iterations = 30;
constexpr double max_rank_gap = 1e-4;  // sigma_{nb+1} / sigma_nb of the projected probes (4.11)

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

// JSON has no infinity nor NaN: an exactly defective eigenvalue reports "inf", a failed measure "nan".
nlohmann::json json_number(double x) {
  if (std::isnan(x)) return "nan";
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json("inf");
}

// Kept eigentriplets (4.3): one per real eigenvalue and per conjugate pair
// (the member with positive imaginary part), right and left eigenvectors of
// unit 2-norm from one dgeev call; left: u^H A = lambda u^H.
struct Eigentriplets {
  VectorXcd values;
  MatrixXcd right, left;
  std::vector<bool> real;
  VectorXcd spectrum;  // all N eigenvalues
};

Eigentriplets eigentriplets(MatrixXd a) {
  const Index n = a.rows();
  MatrixXd vl(n, n), vr(n, n);
  VectorXd wr(n), wi(n);
  const lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'V', 'V', static_cast<lapack_int>(n), a.data(),
                                        static_cast<lapack_int>(n), wr.data(), wi.data(), vl.data(),
                                        static_cast<lapack_int>(n), vr.data(), static_cast<lapack_int>(n));
  if (info != 0)
    throw NumericalError("decoupled integrator: LAPACK dgeev failed on the " + std::to_string(n) + "x" +
                         std::to_string(n) + " state matrix (info " + std::to_string(info) +
                         (info > 0 ? ", the QR algorithm did not converge)" : ", invalid argument)"));
  Eigentriplets e;
  e.spectrum = (wr.cast<Complex>() + Complex(0, 1) * wi.cast<Complex>()).eval();
  const Index kept = (wi.array() >= 0.0).count();
  e.values.resize(kept);
  e.right.resize(n, kept);
  e.left.resize(n, kept);
  Index k = 0;
  for (Index j = 0; j < n; ++k) {
    e.values(k) = e.spectrum(j);
    if (wi(j) == 0.0) {
      e.right.col(k) = vr.col(j).cast<Complex>();
      e.left.col(k) = vl.col(j).cast<Complex>();
      e.real.push_back(true);
      j += 1;
    } else {  // LAPACK stores a pair as (re, im) columns j, j+1
      e.right.col(k) = vr.col(j).cast<Complex>() + Complex(0, 1) * vr.col(j + 1).cast<Complex>();
      e.left.col(k) = vl.col(j).cast<Complex>() + Complex(0, 1) * vl.col(j + 1).cast<Complex>();
      e.real.push_back(false);
      j += 2;
    }
  }
  return e;
}

// Single-linkage clusters of (nearly) equal kept eigenvalues of the same
// kind (real with real, pair with pair), (4.4).
std::vector<std::vector<Index>> clusters(const Eigentriplets& e, double tolerance) {
  const Index k = e.values.size();
  std::vector<Index> parent(k);
  std::iota(parent.begin(), parent.end(), Index{0});
  const std::function<Index(Index)> root = [&](Index i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
  for (Index i = 0; i < k; ++i)
    for (Index j = i + 1; j < k; ++j)
      if (e.real[i] == e.real[j] && std::abs(e.values(i) - e.values(j)) <= tolerance)
        parent[root(j)] = root(i);
  std::vector<std::vector<Index>> groups(k);
  for (Index i = 0; i < k; ++i) groups[root(i)].push_back(i);
  std::erase_if(groups, [](const auto& g) { return g.empty(); });
  return groups;
}

MatrixXcd columns(const MatrixXcd& m, const std::vector<Index>& index) {
  return m(Eigen::all, index);
}

double spectral_norm(const MatrixXcd& m) {
  return std::sqrt(Eigen::SelfAdjointEigenSolver<MatrixXcd>(m.adjoint() * m, Eigen::EigenvaluesOnly)
                       .eigenvalues()
                       .maxCoeff());
}

// Cluster condition (4.10): ||V_c|| ||U_c|| / sigma_min(U_c^H V_c) for unit
// columns; 1 / |u^H v| for a single eigenvalue.
double cluster_condition(const MatrixXcd& v, const MatrixXcd& u, const MatrixXcd& overlap) {
  const double sigma_min = Eigen::JacobiSVD<MatrixXcd>(overlap).singularValues().minCoeff();
  return spectral_norm(v) * spectral_norm(u) / sigma_min;
}

// Good (decoupled) coordinates after cluster biorthonormalisation (4.4), and
// the kept eigenvalues sent to the exact block.
struct Split {
  std::vector<Index> good, bad;
  MatrixXcd good_left;  // W_g: rows in the order of `good`
  double max_condition = 0, max_good_condition = 0;
  nlohmann::json cluster_report = nlohmann::json::array();
};

Split split_by_condition(const Eigentriplets& e, const std::vector<std::vector<Index>>& groups,
                         double max_condition) {
  Split split;
  std::vector<MatrixXcd> rows;
  for (const auto& group : groups) {
    const MatrixXcd v = columns(e.right, group), u = columns(e.left, group);
    const MatrixXcd overlap = u.adjoint() * v;
    const double condition = cluster_condition(v, u, overlap);
    const bool exact_block = !(condition <= max_condition);
    split.max_condition = std::max(split.max_condition, condition);
    if (group.size() > 1)
      split.cluster_report.push_back({{"size", group.size()},
                                      {"eigenvalue", {e.values(group[0]).real(), e.values(group[0]).imag()}},
                                      {"condition", json_number(condition)},
                                      {"exact_block", exact_block}});
    if (exact_block) {
      split.bad.insert(split.bad.end(), group.begin(), group.end());
      continue;
    }
    split.max_good_condition = std::max(split.max_good_condition, condition);
    split.good.insert(split.good.end(), group.begin(), group.end());
    rows.push_back(overlap.fullPivLu().solve(u.adjoint()));  // W_c = (U_c^H V_c)^-1 U_c^H
  }
  split.good_left.resize(static_cast<Index>(split.good.size()), e.right.rows());
  Index row = 0;
  for (const auto& r : rows) {
    split.good_left.middleRows(row, r.rows()) = r;
    row += r.rows();
  }
  return split;
}

MatrixXd gaussian_matrix(Index rows, Index cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return MatrixXd::NullaryExpr(rows, cols, [&]() { return normal(rng); });
}

struct ExactBlock {
  MatrixXd right, left, matrix;  // Z, W_b, T (4.11)
  double residual = 0, rank_gap = 0, projector_norm = 1;
};

// Leading `count` left singular vectors, and sigma_count / sigma_{count-1}.
std::pair<MatrixXd, double> leading_basis(const MatrixXd& probes, Index count) {
  const Eigen::BDCSVD<MatrixXd> svd(probes, Eigen::ComputeThinU);
  const VectorXd& sigma = svd.singularValues();
  const double gap = count < sigma.size() ? sigma(count) / sigma(count - 1) : 0.0;
  return {svd.matrixU().leftCols(count), gap};
}

// Basis of the invariant subspace of the bad eigenvalues from the
// complementary spectral projector I - P_g, P_g x = Re(V_g diag(w) W_g x),
// applied to random probes (4.11).
ExactBlock exact_block(const MatrixXd& a, const MatrixXcd& v_good, const MatrixXcd& w_good,
                       const ArrayXd& weights, Index size) {
  std::mt19937_64 rng(probe_seed);
  const Index probes = std::min(size + oversampling, a.rows());
  const MatrixXd right_probes = gaussian_matrix(a.rows(), probes, rng);
  const MatrixXd left_probes = gaussian_matrix(a.rows(), probes, rng);
  const MatrixXd projected_right =
      right_probes - (v_good * (weights.matrix().asDiagonal() * (w_good * right_probes))).real();
  const MatrixXd projected_left =
      left_probes -
      (w_good.transpose() * (weights.matrix().asDiagonal() * (v_good.transpose() * left_probes))).real();
  ExactBlock block;
  const auto [z, right_gap] = leading_basis(projected_right, size);
  const auto [y, left_gap] = leading_basis(projected_left, size);
  block.rank_gap = std::max(right_gap, left_gap);
  const MatrixXd overlap = y.transpose() * z;
  block.projector_norm = 1.0 / Eigen::JacobiSVD<MatrixXd>(overlap).singularValues().minCoeff();
  block.right = z;
  block.left = overlap.fullPivLu().solve(y.transpose());  // W_b Z = I
  const MatrixXd az = a * z;
  block.matrix = block.left * az;
  block.residual = (az - z * block.matrix).norm() / a.norm();
  return block;
}

void check_block(const ExactBlock& block, Index size, const SpectralOptions& options) {
  const std::string what = "decoupled integrator: the invariant subspace of the " + std::to_string(size) +
                           " defective or ill-conditioned eigenvalues ";
  if (!(block.rank_gap <= max_rank_gap))
    throw NumericalError(what + "has no clear dimension (singular value gap " + number(block.rank_gap) +
                         " > " + number(max_rank_gap) + ")");
  if (!(block.projector_norm <= options.max_eigenvalue_condition))
    throw NumericalError(what + "is not separated from the rest of the spectrum (spectral projector norm " +
                         number(block.projector_norm) + " > max_eigenvalue_condition " +
                         number(options.max_eigenvalue_condition) + ")");
  if (!(block.residual <= options.block_residual_tolerance))
    throw NumericalError(what + "could not be computed accurately (||A Z - Z T|| / ||A|| = " +
                         number(block.residual) + " > " + number(options.block_residual_tolerance) + ")");
}

// Real form of (4.5) in the scaled coordinates: z = [Re c (k); -Im c over
// the pairs; s_b] with c = weights .* s, x~ = basis z, z = rows x~, and
// basis = [Re V, Im V_pairs, Z] (N x N, complete).
std::vector<Index> pair_positions(const ArrayXd& weights) {
  std::vector<Index> pairs;
  for (Index j = 0; j < weights.size(); ++j)
    if (weights(j) == 2.0) pairs.push_back(j);
  return pairs;
}

MatrixXd real_basis(const MatrixXcd& v, const std::vector<Index>& pairs, const MatrixXd& z) {
  const Index k = v.cols(), p = static_cast<Index>(pairs.size());
  MatrixXd basis(v.rows(), k + p + z.cols());
  basis.leftCols(k) = v.real();
  basis.middleCols(k, p) = v(Eigen::all, pairs).imag();
  basis.rightCols(z.cols()) = z;
  return basis;
}

MatrixXd real_rows(const MatrixXcd& w, const ArrayXd& weights, const std::vector<Index>& pairs,
                   const MatrixXd& block_left) {
  const Index k = w.rows(), p = static_cast<Index>(pairs.size());
  MatrixXd rows(k + p + block_left.rows(), w.cols());
  rows.topRows(k) = weights.matrix().asDiagonal() * w.real();
  rows.middleRows(k, p) = -2.0 * w(pairs, Eigen::all).imag();
  rows.bottomRows(block_left.rows()) = block_left;
  return rows;
}

// The complex rows W back from real_rows (a real eigenvalue's row is real).
MatrixXcd complex_rows(const MatrixXd& rows, const ArrayXd& weights, const std::vector<Index>& pairs) {
  const Index k = weights.size();
  MatrixXcd w = (weights.inverse().matrix().asDiagonal() * rows.topRows(k)).cast<Complex>();
  for (size_t p = 0; p < pairs.size(); ++p)
    w.row(pairs[p]) += Complex(0, -0.5) * rows.row(k + static_cast<Index>(p)).cast<Complex>();
  return w;
}

// Lambda_R z: c -> lambda c on the decoupled part, s_b -> T s_b on the block.
VectorXd real_dynamics_times(const VectorXcd& lambda, const std::vector<Index>& pairs, const MatrixXd& t,
                             const VectorXd& z) {
  const Index k = lambda.size();
  VectorXcd c = z.head(k).cast<Complex>();
  for (size_t p = 0; p < pairs.size(); ++p) c(pairs[p]) -= Complex(0, z(k + static_cast<Index>(p)));
  c = lambda.cwiseProduct(c);
  VectorXd out(z.size());
  out.head(k) = c.real();
  for (size_t p = 0; p < pairs.size(); ++p) out(k + static_cast<Index>(p)) = -c(pairs[p]).imag();
  out.tail(t.rows()) = t * z.tail(t.rows());
  return out;
}

// Two Newton-Schulz steps W <- W + (I - W V) W, each squaring the defect
// I - W V (4.4a): rows from left eigenvectors are biorthonormal only to
// ~eps kappa^2 across eigenvalues (u_i^H v_j / u_i^H v_i with u_i^H v_i ~
// 1/kappa), refined rows to ~eps kappa.
void refine_rows(const MatrixXd& basis, MatrixXd& rows) {
  for (int step = 0; step < 2; ++step) {
    MatrixXd defect = -rows * basis;
    defect.diagonal().array() += 1.0;
    rows += defect * rows;
  }
}

// ||M||_2 by power iteration on M^T M from a random start (an estimate from below).
double estimated_norm(const MatrixXd& m, std::mt19937_64& rng) {
  VectorXd z = gaussian_matrix(m.cols(), 1, rng);
  double norm_squared = 0;
  for (int it = 0; it < power_iterations && z.norm() > 0; ++it) {
    z.normalize();
    z = m.transpose() * (m * z);
    norm_squared = z.norm();
  }
  return std::sqrt(norm_squared);
}

// Biorthogonality ||W_R V_R z - z|| / ||z|| and eigen-residual
// ||W_R A V_R z - Lambda_R z|| / (rho ||z||), largest over random probes, and
// cond(V_R) ~ ||V_R|| ||W_R|| by power iteration: O(N^2) each, never O(N^3).
void report_residuals(const MatrixXd& a, const MatrixXd& basis, const MatrixXd& rows,
                      const std::function<VectorXd(const VectorXd&)>& dynamics_times, double spectral_radius,
                      nlohmann::json& report) {
  std::mt19937_64 rng(probe_seed + 1);
  double biorthogonality = 0, eigen = 0;
  for (Index p = 0; p < residual_probes; ++p) {
    const VectorXd z = gaussian_matrix(basis.cols(), 1, rng);
    const VectorXd x = basis * z;
    biorthogonality = std::max(biorthogonality, (rows * x - z).norm() / z.norm());
    eigen = std::max(
        eigen, (rows * (a * x) - dynamics_times(z)).norm() / (std::max(spectral_radius, eps) * z.norm()));
  }
  report["biorthogonality_residual"] = biorthogonality;
  report["eigen_residual"] = eigen;
  report["estimated_norm_V"] = estimated_norm(basis, rng);
  report["estimated_norm_W"] = estimated_norm(rows, rng);
  report["estimated_condition_V"] =
      report["estimated_norm_V"].get<double>() * report["estimated_norm_W"].get<double>();
}

void check_block_size(Index block_size, const SpectralOptions& options) {
  if (block_size > options.max_block_size)
    throw NumericalError("decoupled integrator: " + std::to_string(block_size) +
                         " eigenvalues are defective or ill-conditioned (condition above " +
                         number(options.max_eigenvalue_condition) +
                         "); the exact block integration is limited to " +
                         std::to_string(options.max_block_size) +
                         " (DecoupledOptions::max_exact_block_size). Raise the limits or use Newmark / "
                         "Dormand-Prince");
}

// The larger of a and b, where b is a diagnostics number: "inf" and "nan" (json_number, or a NaN that
// nlohmann wrote as null) win.
double largest(double a, const nlohmann::json& b) {
  if (!b.is_number()) return b == "inf" ? std::numeric_limits<double>::infinity() : std::nan("");
  const double x = b.get<double>();
  return std::isnan(a) || std::isnan(x) ? std::nan("") : std::max(a, x);
}

// Diagnostics of a direct sum (4.2a): counts add up, conditions and residuals take the worst block (the
// eigen-residual rescaled to the largest spectral radius), cond(V) = max ||V_b|| max ||W_b|| exactly for
// block-diagonal V and W.
nlohmann::json merged_diagnostics(const std::vector<StateSpaceBasis>& parts, Index state_size) {
  nlohmann::json merged = parts.front().diagnostics();
  merged["state_size"] = state_size;
  merged["uncoupled_blocks"] = nlohmann::json::array();
  merged["seconds"] = nlohmann::json::array();  // each block's phases (they run side by side)
  double radius = 0, condition = 0, decoupled_condition = 0, residual = 0, rank_gap = 0, projector = 0;
  double biorthogonality = 0, scaled_eigen = 0, norm_v = 0, norm_w = 0;
  Index decoupled = 0, block_size = 0;
  nlohmann::json counts = nlohmann::json::object(), clusters = nlohmann::json::array();
  for (const StateSpaceBasis& part : parts) {
    const nlohmann::json& d = part.diagnostics();
    merged["uncoupled_blocks"].push_back(d["state_size"]);
    merged["seconds"].push_back(d["seconds"]);
    decoupled += d["decoupled_coordinates"].get<Index>();
    for (const auto& [kind, count] : d["eigenvalues"].items())
      counts[kind] = counts.value(kind, Index{0}) + count.get<Index>();
    const double part_radius = d["spectral_radius"].get<double>();
    radius = std::max(radius, part_radius);
    condition = largest(condition, d["max_eigenvalue_condition"]);
    decoupled_condition = largest(decoupled_condition, d["max_decoupled_eigenvalue_condition"]);
    for (const auto& cluster : d["clusters"]) clusters.push_back(cluster);
    block_size += d["exact_block"]["size"].get<Index>();
    residual = largest(residual, d["exact_block"]["residual"]);
    rank_gap = largest(rank_gap, d["exact_block"]["rank_gap"]);
    projector = largest(projector, d["exact_block"]["projector_norm"]);
    biorthogonality = largest(biorthogonality, d["biorthogonality_residual"]);
    scaled_eigen = largest(scaled_eigen, d["eigen_residual"].get<double>() * part_radius);
    norm_v = largest(norm_v, d["estimated_norm_V"]);
    norm_w = largest(norm_w, d["estimated_norm_W"]);
  }
  merged["decoupled_coordinates"] = decoupled;
  merged["eigenvalues"] = counts;
  merged["spectral_radius"] = radius;
  merged["max_eigenvalue_condition"] = json_number(condition);
  merged["max_decoupled_eigenvalue_condition"] = json_number(decoupled_condition);
  merged["clusters"] = clusters;
  merged["exact_block"] = {{"size", block_size},
                           {"residual", json_number(residual)},
                           {"rank_gap", json_number(rank_gap)},
                           {"projector_norm", json_number(projector)}};
  merged["biorthogonality_residual"] = biorthogonality;
  merged["eigen_residual"] = radius > 0 ? scaled_eigen / radius : scaled_eigen;
  merged["estimated_norm_V"] = norm_v;
  merged["estimated_norm_W"] = norm_w;
  merged["estimated_condition_V"] = norm_v * norm_w;
  return merged;
}

nlohmann::json eigenvalue_counts(const VectorXcd& spectrum, double spectral_radius, Index defective) {
  const double zero = std::sqrt(eps) * spectral_radius;  // a defective zero splits by ~sqrt(eps) (4.10)
  Index real = 0, pairs = 0, zeros = 0, overdamped = 0, unstable = 0;
  for (const Complex& lambda : spectrum) {
    const bool is_zero = std::abs(lambda) <= zero;
    if (lambda.imag() == 0.0) ++real;
    if (lambda.imag() > 0.0) ++pairs;
    if (is_zero) ++zeros;
    if (lambda.imag() == 0.0 && !is_zero && lambda.real() < 0.0) ++overdamped;
    if (lambda.real() > zero) ++unstable;
  }
  return {{"real", real},
          {"complex_pairs", pairs},
          {"zero", zeros},
          {"defective", defective},
          {"overdamped_real_pairs", overdamped / 2},
          {"positive_real_part", unstable}};
}

}  // namespace

StateSpaceBasis::StateSpaceBasis(const MatrixXd& state_matrix, const VectorXd& scaling,
                                 const SpectralOptions& options) {
  const Index n = state_matrix.rows();
  if (!state_matrix.allFinite())
    throw InputError("decoupled integrator: the state matrix has non-finite entries");
  log::Stopwatch clock;
  nlohmann::json seconds;
  // (4.10): decompose A~ = D A D^-1, where conditioning means something.
  const MatrixXd scaled = scaling.asDiagonal() * state_matrix * scaling.cwiseInverse().asDiagonal();
  const Eigentriplets e = eigentriplets(scaled);
  seconds["eigen_decomposition"] = clock.lap();
  const double spectral_radius = e.spectrum.cwiseAbs().maxCoeff();
  const Split split = split_by_condition(e, clusters(e, options.cluster_tolerance * spectral_radius),
                                         options.max_eigenvalue_condition);

  eigenvalues_ = e.values(split.good);
  weights_.resize(eigenvalues_.size());
  for (Index j = 0; j < eigenvalues_.size(); ++j)
    weights_(j) = e.real[split.good[j]] ? 1.0 : 2.0;  // x = sum_real v s + 2 Re sum_pairs v s (4.5)
  const MatrixXcd scaled_right = columns(e.right, split.good);

  Index block_size = 0;
  for (Index j : split.bad) block_size += e.real[j] ? 1 : 2;
  check_block_size(block_size, options);
  ExactBlock block;
  if (block_size > 0) {
    block = exact_block(scaled, scaled_right, split.good_left, weights_, block_size);
    check_block(block, block_size, options);
  }

  // Rows: refined left eigenvectors (4.4a), or the study's pinv(V) (4.14) of
  // the unscaled eigenvectors, expressed for x~ = D x.
  const std::vector<Index> pairs = pair_positions(weights_);
  const VectorXd inverse_scaling = scaling.cwiseInverse();
  right_ = inverse_scaling.cast<Complex>().asDiagonal() * scaled_right;
  const MatrixXd basis = real_basis(scaled_right, pairs, block.right);
  MatrixXd rows;
  if (options.pseudoinverse) {
    const MatrixXcd pinv = right_.cols() > 0
                               ? MatrixXcd(right_.completeOrthogonalDecomposition().pseudoInverse())
                               : MatrixXcd(0, n);
    rows = real_rows(pinv * inverse_scaling.cast<Complex>().asDiagonal(), weights_, pairs, block.left);
  } else {
    rows = real_rows(split.good_left, weights_, pairs, block.left);
    refine_rows(basis, rows);
    block.left = rows.bottomRows(block_size);
    block.matrix = block.left * (scaled * block.right);
  }
  left_ = complex_rows(rows, weights_, pairs) * scaling.cast<Complex>().asDiagonal();
  seconds["left_rows"] = clock.lap();
  block_right_ = inverse_scaling.asDiagonal() * block.right;
  block_left_ = block.left * scaling.asDiagonal();
  block_matrix_ = block.matrix;

  diagnostics_ = {{"state_size", n},
                  {"decoupled_coordinates", eigenvalues_.size()},
                  {"inverse", options.pseudoinverse ? "pseudoinverse" : "left_eigenvectors"},
                  {"eigenvalues", eigenvalue_counts(e.spectrum, spectral_radius, block_size)},
                  {"spectral_radius", spectral_radius},
                  {"max_eigenvalue_condition", json_number(split.max_condition)},
                  {"max_decoupled_eigenvalue_condition", split.max_good_condition},
                  {"clusters", split.cluster_report},
                  {"exact_block",
                   {{"size", block_size},
                    {"residual", block.residual},
                    {"rank_gap", block.rank_gap},
                    {"projector_norm", block.projector_norm}}}};
  report_residuals(
      scaled, basis, rows,
      [&](const VectorXd& z) { return real_dynamics_times(eigenvalues_, pairs, block_matrix_, z); },
      spectral_radius, diagnostics_);
  seconds["checks"] = clock.lap();
  diagnostics_["seconds"] = seconds;
}

StateSpaceBasis StateSpaceBasis::direct_sum(const std::vector<StateSpaceBasis>& parts,
                                            const std::vector<std::vector<Index>>& state_coordinates,
                                            Index state_size, const SpectralOptions& options) {
  Index k = 0, nb = 0;
  for (const StateSpaceBasis& part : parts) {
    k += part.eigenvalues_.size();
    nb += part.block_matrix_.rows();
  }
  check_block_size(nb, options);
  StateSpaceBasis sum;
  sum.eigenvalues_.resize(k);
  sum.weights_.resize(k);
  sum.right_ = MatrixXcd::Zero(state_size, k);
  sum.left_ = MatrixXcd::Zero(k, state_size);
  sum.block_right_ = MatrixXd::Zero(state_size, nb);
  sum.block_left_ = MatrixXd::Zero(nb, state_size);
  sum.block_matrix_ = MatrixXd::Zero(nb, nb);
  Index at = 0, block_at = 0;
  for (size_t b = 0; b < parts.size(); ++b) {
    const StateSpaceBasis& part = parts[b];
    const std::vector<Index>& rows = state_coordinates[b];
    const Index kb = part.eigenvalues_.size(), nbb = part.block_matrix_.rows();
    sum.eigenvalues_.segment(at, kb) = part.eigenvalues_;
    sum.weights_.segment(at, kb) = part.weights_;
    sum.right_(rows, Eigen::seqN(at, kb)) = part.right_;
    sum.left_(Eigen::seqN(at, kb), rows) = part.left_;
    sum.block_right_(rows, Eigen::seqN(block_at, nbb)) = part.block_right_;
    sum.block_left_(Eigen::seqN(block_at, nbb), rows) = part.block_left_;
    sum.block_matrix_.block(block_at, block_at, nbb, nbb) = part.block_matrix_;
    at += kb;
    block_at += nbb;
  }
  sum.diagnostics_ = merged_diagnostics(parts, state_size);
  return sum;
}

}  // namespace railmodal::solver
