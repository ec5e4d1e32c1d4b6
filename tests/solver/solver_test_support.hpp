// Closed-form single-degree-of-freedom responses and small model builders for
// the integrator tests. The closed forms are written out here from the
// ODE theory, independently of the library's eigen-decomposition.
#pragma once

#include <cmath>
#include <complex>
#include <functional>
#include <random>

#include "solver/integrators.hpp"

namespace railmodal::solver::test {

// q'' + 2 zeta omega q' + omega^2 q = F(t), unit mass.
struct Oscillator {
  double omega;
  double zeta;
};

// Free response from q(0) = q0, q'(0) = v0 (omega > 0).
inline double free_response(const Oscillator& o, double q0, double v0, double t) {
  const double decay = o.zeta * o.omega;
  if (o.zeta < 1.0) {
    const double wd = o.omega * std::sqrt(1.0 - o.zeta * o.zeta);
    return std::exp(-decay * t) * (q0 * std::cos(wd * t) + (v0 + decay * q0) / wd * std::sin(wd * t));
  }
  if (o.zeta == 1.0) return std::exp(-o.omega * t) * (q0 + (v0 + o.omega * q0) * t);
  const double root = o.omega * std::sqrt(o.zeta * o.zeta - 1.0);
  const double r1 = -decay + root, r2 = -decay - root;
  return ((v0 - r2 * q0) * std::exp(r1 * t) - (v0 - r1 * q0) * std::exp(r2 * t)) / (r1 - r2);
}

// Response from rest to F = f0 + f1 t: particular solution
// (f0 + f1 t)/omega^2 - 2 zeta f1/omega^3 plus the free response cancelling
// its initial values. omega = 0 with zeta = 0 is the free mass
// q = f0 t^2/2 + f1 t^3/6.
inline double ramp_response(const Oscillator& o, double f0, double f1, double t) {
  if (o.omega == 0.0) return f0 * t * t / 2.0 + f1 * t * t * t / 6.0;
  const double w2 = o.omega * o.omega;
  const double qp0 = f0 / w2 - 2.0 * o.zeta * f1 / (w2 * o.omega), vp0 = f1 / w2;
  return qp0 + vp0 * t + free_response(o, -qp0, -vp0, t);
}

// Response from rest to F = a sin(w t): particular Im(H a e^{i w t}),
// H = 1 / (omega^2 - w^2 + 2 i zeta omega w).
inline double sine_response(const Oscillator& o, double a, double w, double t) {
  const std::complex<double> gain =
      a / std::complex<double>(o.omega * o.omega - w * w, 2.0 * o.zeta * o.omega * w);
  const auto particular = [&](double time) { return (gain * std::exp(std::complex<double>(0, w * time))); };
  const double qp0 = particular(0).imag(), vp0 = (std::complex<double>(0, w) * particular(0)).imag();
  return particular(t).imag() + free_response(o, -qp0, -vp0, t);
}

inline DenseSecondOrderSystem oscillator_system(const Oscillator& o) {
  return DenseSecondOrderSystem(MatrixXd(), MatrixXd::Constant(1, 1, 2.0 * o.zeta * o.omega),
                                MatrixXd::Constant(1, 1, o.omega * o.omega), MatrixXd::Ones(1, 1),
                                MatrixXd::Ones(1, 1));
}

// max_i |u_i - exact(t_i)| / max_i |exact(t_i)|
inline double max_relative_error(const IntegrationResult& r, Eigen::Index row,
                                 const std::function<double(double)>& exact) {
  double error = 0.0, scale = 0.0;
  for (Eigen::Index i = 0; i < r.time.size(); ++i) {
    const double e = exact(r.time(i));
    error = std::max(error, std::abs(r.outputs(row, i) - e));
    scale = std::max(scale, std::abs(e));
  }
  return error / scale;
}

// max |a − reference| / max |reference| over every entry (series of several rows compared at once).
inline double relative_max(const MatrixXd& a, const MatrixXd& reference) {
  return (a - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff();
}

inline VectorXd output_series(const IntegrationResult& r, Eigen::Index row) {
  return r.outputs.row(row).transpose();
}

inline MatrixXd random_matrix(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  return MatrixXd::NullaryExpr(rows, cols, [&]() { return normal(rng); });
}

inline MatrixXd random_orthogonal(Eigen::Index n, unsigned seed) {
  return Eigen::HouseholderQR<MatrixXd>(random_matrix(n, n, seed)).householderQ();
}

inline LoadFunction constant_load(VectorXd value) {
  return [value](double, VectorXd& f) { f = value; };
}

inline LoadFunction ramp_load(double f0, double f1) {
  return [f0, f1](double t, VectorXd& f) { f(0) = f0 + f1 * t; };
}

}  // namespace railmodal::solver::test
