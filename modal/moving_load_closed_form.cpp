#include "modal/moving_load_closed_form.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/artifact.hpp"
#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::modal {

namespace {

using Complex = std::complex<double>;
constexpr Complex kI{0.0, 1.0};

// Roots of the monic quartic P(z) = z⁴ + a2 z² + a1 z + a0 as eigenvalues of
// its companion matrix, each polished by two Newton steps on P.
std::array<Complex, 4> quartic_roots(Complex a2, Complex a1, Complex a0) {
  Eigen::Matrix4cd companion = Eigen::Matrix4cd::Zero();
  companion.diagonal(-1).setOnes();
  companion(0, 3) = -a0;
  companion(1, 3) = -a1;
  companion(2, 3) = -a2;
  const Eigen::ComplexEigenSolver<Eigen::Matrix4cd> solver(companion, false);
  std::array<Complex, 4> roots;
  for (int j = 0; j < 4; ++j) {
    Complex z = solver.eigenvalues()(j);
    for (int step = 0; step < 2; ++step) {
      const Complex p = ((z * z + a2) * z + a1) * z + a0;
      const Complex dp = (4.0 * z * z + 2.0 * a2) * z + a1;
      z -= p / dp;
    }
    roots[static_cast<std::size_t>(j)] = z;
  }
  return roots;
}

}  // namespace

double critical_speed(const BeamProperties& p) {
  return std::pow(4.0 * p.bed_stiffness * p.bending_stiffness() / (p.mass_per_length * p.mass_per_length),
                  0.25);
}

MovingLoadSteadyState::MovingLoadSteadyState(const BeamProperties& p, double speed) {
  validate(p, "moving-load closed form");
  if (!(p.bed_stiffness > 0.0)) {
    throw InputError(
        "moving-load closed form: bed-stiffness must be positive (a free infinite beam has no steady state)");
  }
  if (!std::isfinite(speed)) throw InputError("moving-load closed form: speed must be finite");
  const double v_cr = critical_speed(p);
  if (p.bed_damping == 0.0 && std::abs(speed) >= v_cr) {
    throw InputError(log::cat("moving-load closed form: an undamped beam at or above its critical speed ",
                              v_cr, " m/s has no bounded steady state (speed ", speed, " m/s)"));
  }
  // D(κ) = EI β⁴ P(κ/β), β = (k / 4EI)^(1/4) (eq. 2.10): P has O(1) coefficients.
  const double ei = p.bending_stiffness();
  const double beta = std::pow(p.bed_stiffness / (4.0 * ei), 0.25);
  const Complex a2 = -p.mass_per_length * speed * speed / (ei * beta * beta);
  const Complex a1 = -kI * p.bed_damping * speed / (ei * beta * beta * beta);
  std::array<Complex, 4> roots = quartic_roots(a2, a1, 4.0);
  // Upper half-plane roots first (eq. 2.11 closes the contour there for ξ > 0).
  std::sort(roots.begin(), roots.end(), [](Complex a, Complex b) { return a.imag() > b.imag(); });
  if (!(roots[1].imag() > 0.0 && roots[2].imag() < 0.0)) {
    throw NumericalError(log::cat("moving-load closed form: a root of D lies on the real axis (speed ", speed,
                                  " m/s at the critical speed?)"));
  }
  for (std::size_t j = 0; j < 4; ++j) {
    for (std::size_t l = j + 1; l < 4; ++l) {
      // A double root (of the scaled P, roots O(1)) has no simple residue; it occurs only at the undamped
      // critical speed.
      if (std::abs(roots[j] - roots[l]) < 1e-8) {
        throw NumericalError(
            log::cat("moving-load closed form: D has a double root at speed ", speed, " m/s"));
      }
    }
  }
  for (std::size_t j = 0; j < 4; ++j) {
    const Complex kappa = beta * roots[j];
    const Complex slope = (4.0 * ei * kappa * kappa - 2.0 * p.mass_per_length * speed * speed) * kappa -
                          kI * p.bed_damping * speed;  // D'(κ)
    wavenumbers_[j] = kappa;
    inverse_slopes_[j] = 1.0 / slope;
  }
}

double MovingLoadSteadyState::compliance(double xi) const {
  // Eq. 2.11: w/F = i Σ_upper e^{iκξ}/D'(κ) ahead (ξ ≥ 0), −i Σ_lower behind.
  const std::size_t first = xi >= 0.0 ? 0 : 2;
  const Complex orientation = xi >= 0.0 ? kI : -kI;
  Complex sum = 0.0;
  for (std::size_t j = first; j < first + 2; ++j)
    sum += std::exp(kI * wavenumbers_[j] * xi) * inverse_slopes_[j];
  return (orientation * sum).real();  // the imaginary part cancels: roots pair as κ, −κ̄
}

MovingLoadProfile moving_load_profile(const MovingLoadSteadyState& steady_state, double force,
                                      double half_width, Eigen::Index points) {
  if (!(half_width > 0.0) || !std::isfinite(half_width)) {
    throw InputError(log::cat("moving-load profile: half-width must be positive, got ", half_width));
  }
  if (points < 3 || points % 2 == 0) {
    throw InputError(
        "moving-load profile: the number of points must be odd and at least 3 (so ξ = 0 is on the "
        "grid), got " +
        std::to_string(points));
  }
  MovingLoadProfile profile;
  profile.contact_displacement = force * steady_state.compliance(0.0);
  const Eigen::Index half = points / 2;
  profile.xi =
      Eigen::VectorXd::NullaryExpr(points, [&](Eigen::Index i) { return (i - half) * (half_width / half); });
  profile.w = profile.xi.unaryExpr([&](double xi) { return force * steady_state.compliance(xi); });
  return profile;
}

void write_moving_load_profile(const MovingLoadProfile& profile, const BeamProperties& properties,
                               double speed, double force, io::ArtifactWriter& writer) {
  writer.write_scalar("contact/w", profile.contact_displacement, "m");
  writer.write("profile/xi", profile.xi, "m");
  writer.write("profile/w", profile.w, "m");
  writer.set_attribute("", "speed", speed);
  writer.set_attribute("", "force", force);
  writer.set_attribute("", "critical_speed", critical_speed(properties));
  writer.set_attribute("", "beam_properties", to_json(properties).dump());
}

}  // namespace railmodal::modal
