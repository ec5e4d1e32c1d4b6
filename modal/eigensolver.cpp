#include "modal/eigensolver.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::modal {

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

namespace {

Eigen::Index selected_count(const Eigen::VectorXd& omega, const ModeSelection& selection) {
  if (selection.count.has_value() == selection.max_frequency_hz.has_value()) {
    throw InputError("mode selection: give exactly one of a mode count and a maximum frequency");
  }
  if (selection.count) {
    if (*selection.count < 1 || *selection.count > omega.size()) {
      throw InputError("mode selection: " + std::to_string(*selection.count) +
                       " modes requested, the model has " + std::to_string(omega.size()) + " DOFs");
    }
    return *selection.count;
  }
  const double f_max = *selection.max_frequency_hz;
  if (!(f_max > 0.0)) throw InputError("mode selection: the maximum frequency must be positive");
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
    throw NumericalError("dense eigensolver: failed (is the mass matrix positive definite?)");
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

ModeQuality mode_quality(const Eigen::SparseMatrix<double>& stiffness,
                         const Eigen::SparseMatrix<double>& mass, const EigenPairs& modes) {
  const double k_norm = one_norm(stiffness), m_norm = one_norm(mass);
  const Eigen::MatrixXd k_phi = stiffness * modes.shapes;
  const Eigen::MatrixXd m_phi = mass * modes.shapes;
  ModeQuality quality;
  if (modes.omega.size() == 0) return quality;
  quality.relative_residual.resize(modes.omega.size());
  for (Eigen::Index r = 0; r < modes.omega.size(); ++r) {
    const double lambda = modes.omega(r) * modes.omega(r);
    quality.relative_residual(r) = (k_phi.col(r) - lambda * m_phi.col(r)).norm() /
                                   ((k_norm + lambda * m_norm) * modes.shapes.col(r).norm());
  }
  quality.max_relative_residual = quality.relative_residual.maxCoeff();
  const Eigen::MatrixXd gram = modes.shapes.transpose() * m_phi;
  quality.orthonormality_error =
      (gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff();
  return quality;
}

void require_accurate(const ModeQuality& quality) {
  // Far above the n ε of a backward-stable solve, far below an error that would show in a response.
  constexpr double kTolerance = 1e-8;
  if (quality.max_relative_residual > kTolerance) {
    Eigen::Index worst = 0;
    quality.relative_residual.maxCoeff(&worst);
    throw NumericalError(log::cat("eigensolver: mode ", worst, " has backward error ",
                                  quality.max_relative_residual, " (> 1e-8)"));
  }
  if (quality.orthonormality_error > kTolerance) {
    throw NumericalError(log::cat("eigensolver: modes not M-orthonormal, max |PhiT M Phi - I| = ",
                                  quality.orthonormality_error));
  }
}

}  // namespace railmodal::modal
