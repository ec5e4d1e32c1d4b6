#include "solver/rational_spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::solver {

using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::VectorXcd;

MatrixXcd PoleExpansion::characteristic(Complex s) const {
  MatrixXcd f = constant;
  for (Index p = 0; p < poles.size(); ++p) f -= observed.col(p) * driven.col(p).transpose() / (s - poles(p));
  for (const Block& g : blocks) {
    const MatrixXcd shifted = s * MatrixXcd::Identity(g.matrix.rows(), g.matrix.rows()) - g.matrix;
    f -= g.observed * shifted.partialPivLu().solve(g.driven);
  }
  return f;
}

MatrixXcd PoleExpansion::characteristic_derivative(Complex s) const {
  MatrixXcd d = MatrixXcd::Zero(constant.rows(), constant.cols());
  for (Index p = 0; p < poles.size(); ++p) {
    const Complex inverse = 1.0 / (s - poles(p));
    d += observed.col(p) * driven.col(p).transpose() * (inverse * inverse);
  }
  for (const Block& g : blocks) {  // d/ds of −A (s − T)⁻¹ B = A (s − T)⁻² B
    const auto lu = (s * MatrixXcd::Identity(g.matrix.rows(), g.matrix.rows()) - g.matrix).partialPivLu();
    d += g.observed * lu.solve(lu.solve(g.driven));
  }
  return d;
}

namespace {

// A coupling below this many ulps of ρ moves its pole by less than a dense eigensolver's own backward error
// (‖A‖ ε): the pole is the coupled eigenvalue (6.150).
constexpr double kDeflationUlps = 4.0;
// A multiple root converges only linearly and is defined only to about √ε ρ (a dense solver's accuracy for
// it, the spin's double zero among them); a root whose last correction exceeds that is a failure.
constexpr double kAcceptedCorrection = 1e-8;
// A block's coupling below this fraction of its scale is the error of its shapes: the spin's contact points
// move along x by geometry, yet the FE spin eigenvector's normal part there is 4e-5 of its scale on the paper
// wheelset (its ω is ~1e-3 rad/s, not 0, so it mixes with the suspended modes). Kept, such a coupling splits
// the spin's exact double zero into a pair ~√(coupling) from 0, where (s − T) of the non-normal block is
// singular to the working precision and no residue survives; dropped, the eigenvalues move by less than the
// coupling.
constexpr double kRoundOffCoupling = 1e-4;

struct Workspace {
  const PoleExpansion& e;
  std::vector<Index> live_poles;   // poles F sees (not deflated)
  std::vector<Index> live_blocks;  // blocks F sees
};

// p'(s)/p(s) of (6.149) over the live poles and blocks: Σ 1/(s − λ) + Σ tr (s − T)⁻¹ + tr(F⁻¹ F').
Complex logarithmic_derivative(const Workspace& w, Complex s) {
  const PoleExpansion& e = w.e;
  const Index nc = e.coupling_size();
  MatrixXcd f = e.constant, d = MatrixXcd::Zero(nc, nc);
  Complex poles_sum = 0.0;
  for (const Index p : w.live_poles) {
    const Complex inverse = 1.0 / (s - e.poles(p));
    poles_sum += inverse;
    for (Index j = 0; j < nc; ++j) {
      const Complex bj = e.driven(j, p) * inverse;
      for (Index i = 0; i < nc; ++i) {
        const Complex term = e.observed(i, p) * bj;
        f(i, j) -= term;
        d(i, j) += term * inverse;
      }
    }
  }
  for (const Index gi : w.live_blocks) {
    const PoleExpansion::Block& g = e.blocks[gi];
    const auto lu = (s * MatrixXcd::Identity(g.matrix.rows(), g.matrix.rows()) - g.matrix).partialPivLu();
    const MatrixXcd x = lu.solve(g.driven);
    f -= g.observed * x;
    d += g.observed * lu.solve(x);
    poles_sum += lu.inverse().trace();
  }
  return poles_sum + f.partialPivLu().solve(d).trace();
}

// First-order start (6.150): a root near λ_p sits at λ_p + b_pᵀ F_p(λ_p)⁻¹ a_p, F_p being F without the
// poles of λ_p's cluster; the others of the cluster start spread around it.
VectorXcd starting_points(const PoleExpansion& e, double rho, std::vector<bool>& deflated) {
  const Index count = e.poles.size();
  const double cluster = 1e-10 * rho;
  VectorXcd start(count);
  deflated.assign(count, false);
#pragma omp parallel for schedule(dynamic, 16)
  for (Index p = 0; p < count; ++p) {
    const Complex s = e.poles(p);
    MatrixXcd f = e.constant;
    for (Index q = 0; q < count; ++q)
      if (std::abs(e.poles(q) - s) > cluster)
        f -= e.observed.col(q) * e.driven.col(q).transpose() / (s - e.poles(q));
    for (const PoleExpansion::Block& g : e.blocks) {
      const MatrixXcd shifted = s * MatrixXcd::Identity(g.matrix.rows(), g.matrix.rows()) - g.matrix;
      const auto lu = shifted.partialPivLu();
      if (std::abs(lu.determinant()) > 0.0) f -= g.observed * lu.solve(g.driven);
    }
    const Complex shift = e.driven.col(p).transpose() * f.partialPivLu().solve(e.observed.col(p));
    start(p) = s + (std::isfinite(std::abs(shift)) ? shift : Complex(0.0));
    deflated[p] = !(std::abs(e.observed.col(p).norm() * e.driven.col(p).norm()) > 0.0) ||
                  std::abs(shift) <= kDeflationUlps * std::numeric_limits<double>::epsilon() * rho;
  }
  // Distinct starts: Aberth's repulsion needs them.
  for (Index p = 0; p < count; ++p)
    for (Index q = 0, twin = 0; q < p; ++q)
      if (!deflated[p] && !deflated[q] && std::abs(start(p) - start(q)) <= cluster) {
        ++twin;
        start(p) += 1e-7 * rho * std::polar(1.0, 2.4 * static_cast<double>(twin));
      }
  return start;
}

double spectral_scale(const PoleExpansion& e) {
  double rho = e.poles.size() > 0 ? e.poles.cwiseAbs().maxCoeff() : 0.0;
  for (const PoleExpansion::Block& g : e.blocks)
    rho = std::max(rho, g.matrix.eigenvalues().cwiseAbs().maxCoeff());
  return rho > 0.0 ? rho : 1.0;
}

}  // namespace

RationalRoots coupled_roots(const PoleExpansion& e, const RationalRootOptions& options) {
  const Index nc = e.coupling_size();
  if (e.constant.cols() != nc || e.observed.rows() != nc || e.driven.rows() != nc ||
      e.observed.cols() != e.poles.size() || e.driven.cols() != e.poles.size())
    throw std::invalid_argument("coupled_roots: the expansion's sizes do not match");
  const double rho = spectral_scale(e);
  RationalRoots result;
  Workspace w{e, {}, {}};
  std::vector<bool> deflated;
  const VectorXcd start = starting_points(e, rho, deflated);
  std::vector<Complex> z;
  for (Index p = 0; p < e.poles.size(); ++p) {
    if (deflated[p]) {
      result.roots.push_back({e.poles(p), p, 0.0});
    } else {
      w.live_poles.push_back(p);
      z.push_back(start(p));
    }
  }
  const double tiny = kDeflationUlps * std::numeric_limits<double>::epsilon() * rho;
  for (size_t gi = 0; gi < e.blocks.size(); ++gi) {
    const PoleExpansion::Block& g = e.blocks[gi];
    // A nilpotent block (the spin's Jordan block: T² = 0) has the exact eigenvalue 0; a dense solver finds it
    // only to √ε ‖T‖, ±3e-7 1/s for the paper wheelset's, which would read as a growth.
    const bool nilpotent = (g.matrix * g.matrix).norm() <= 1e-12 * g.matrix.squaredNorm();
    const VectorXcd eig = nilpotent ? VectorXcd::Zero(g.matrix.rows()) : VectorXcd(g.matrix.eigenvalues());
    const bool silent = g.observed.norm() * g.driven.norm() <= tiny * e.constant.norm() ||
                        g.observed.norm() <= kRoundOffCoupling * g.observed_scale ||
                        g.driven.norm() <= kRoundOffCoupling * g.driven_scale;
    if (!silent) w.live_blocks.push_back(static_cast<Index>(gi));
    for (Index j = 0; j < eig.size(); ++j) {
      if (silent)
        result.roots.push_back({eig(j), -2 - static_cast<Index>(gi), 0.0});
      else
        z.push_back(eig(j) + 1e-6 * rho * std::polar(1.0, 1.0 + static_cast<double>(j)));
    }
  }

  // Ehrlich–Aberth sweeps (6.151): s_k ← s_k − N_k / (1 − N_k Σ_{j≠k} 1/(s_k − s_j)), N_k = p/p' at s_k.
  const Index n = static_cast<Index>(z.size());
  std::vector<double> correction(n, std::numeric_limits<double>::infinity());
  std::vector<Complex> next(z);
  std::vector<bool> done(n, false);
  const double floor = 1e-9 * rho;
  for (result.sweeps = 0; result.sweeps < options.max_sweeps; ++result.sweeps) {
    if (std::all_of(done.begin(), done.end(), [](bool d) { return d; })) break;
#pragma omp parallel for schedule(dynamic, 8)
    for (Index k = 0; k < n; ++k) {
      if (done[k]) continue;
      const Complex newton = 1.0 / logarithmic_derivative(w, z[k]);
      Complex repulsion = 0.0;
      for (Index j = 0; j < n; ++j)
        if (j != k) repulsion += 1.0 / (z[k] - z[j]);
      Complex step = newton / (1.0 - newton * repulsion);
      if (!std::isfinite(std::abs(step))) step = 0.0;  // on a pole or a twin: the next sweep moves the others
      next[k] = z[k] - step;
      correction[k] = std::abs(step) / (std::abs(z[k]) + floor);
      if (correction[k] <= options.tolerance) done[k] = true;
    }
    z = next;
  }
  Index worst = 0;
  double worst_absolute = 0.0;
  for (Index k = 0; k < n; ++k) {
    const double absolute = correction[k] * (std::abs(z[k]) + floor);
    if (!(absolute <= worst_absolute)) worst = k, worst_absolute = absolute;
    result.largest_correction = std::max(result.largest_correction, correction[k]);
    result.roots.push_back({z[k], -1, absolute});
  }
  result.reduced.constant = e.constant;
  result.reduced.poles.resize(static_cast<Index>(w.live_poles.size()));
  result.reduced.observed.resize(nc, result.reduced.poles.size());
  result.reduced.driven.resize(nc, result.reduced.poles.size());
  for (size_t i = 0; i < w.live_poles.size(); ++i) {
    const Index p = w.live_poles[i], at = static_cast<Index>(i);
    result.reduced.poles(at) = e.poles(p);
    result.reduced.observed.col(at) = e.observed.col(p);
    result.reduced.driven.col(at) = e.driven.col(p);
  }
  for (const Index g : w.live_blocks) result.reduced.blocks.push_back(e.blocks[g]);
  // A root that ended on a live pole (to the deflation's 4 ε ρ) belongs to a pole the contacts hardly move:
  // F⁻¹ has no pole there, F itself is infinite; it is the pole's own eigenvalue (6.150).
  std::vector<bool> taken(e.poles.size(), false);
  for (CoupledRoot& r : result.roots) {
    if (r.deflated_pole != -1) continue;
    for (const Index p : w.live_poles)
      if (!taken[p] && !(std::abs(r.value - e.poles(p)) > tiny)) {
        r = {e.poles(p), p, 0.0};
        taken[p] = true;
        break;
      }
  }
  if (!(worst_absolute <= kAcceptedCorrection * rho))
    throw NumericalError(log::cat("coupled eigenvalues: the Aberth iteration did not converge in ",
                                  result.sweeps, " sweeps (largest relative correction ",
                                  result.largest_correction, ", at s = ", z[worst].real(),
                                  z[worst].imag() < 0.0 ? " - " : " + ", std::abs(z[worst].imag()), "i)"));
  if (!(result.largest_correction <= options.tolerance))
    log::info("coupled eigenvalues: a root at ", z[worst].real(), z[worst].imag() < 0.0 ? " - " : " + ",
              std::abs(z[worst].imag()), "i moved by ", worst_absolute,
              " in the last sweep; largest relative correction ", result.largest_correction, " after ",
              result.sweeps, " sweeps (multiple roots converge to about the square root of the precision)");
  return result;
}

nlohmann::json RationalRoots::diagnostics() const {
  long deflated = 0;
  for (const CoupledRoot& r : roots) deflated += r.deflated_pole != -1;
  return {{"roots", roots.size()},
          {"deflated", deflated},
          {"aberth_sweeps", sweeps},
          {"largest_relative_correction", largest_correction}};
}

RootVectors root_vectors(const PoleExpansion& e, Complex root) {
  const MatrixXcd f = e.characteristic(root);
  const Eigen::JacobiSVD<MatrixXcd> svd(f, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Index last = f.rows() - 1;
  RootVectors v;
  v.right = svd.matrixV().col(last);
  v.left = svd.matrixU().col(last).conjugate();
  const Complex scale = v.left.transpose() * e.characteristic_derivative(root) * v.right;
  v.residue = v.right * v.left.transpose() / scale;
  return v;
}

}  // namespace railmodal::solver
