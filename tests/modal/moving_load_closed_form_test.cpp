// Frýba's steady state of an infinite beam on a viscoelastic Winkler bed
// under a moving load (docs/formulation.md eqs. 2.9–2.13), evaluated by
// residues, against (a) the static closed form, (b) an independent adaptive
// Gauss–Kronrod quadrature of the Fourier integral, (c) the undamped
// near-critical closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <numbers>

#include "common/error.hpp"
#include "modal/moving_load_closed_form.hpp"

namespace railmodal::modal {
namespace {

using Complex = std::complex<double>;

double beta_of(const BeamProperties& p) {
  return std::pow(p.bed_stiffness / (4.0 * p.bending_stiffness()), 0.25);
}

BeamProperties undamped() {
  BeamProperties p;
  p.bed_damping = 0.0;
  return p;
}

// --- Independent evaluation: w(ξ)/F = (1/π) ∫_0^∞ Re[e^{iκξ} / D(κ)] dκ,
// D(κ) = EI κ⁴ − ρA V² κ² − i c V κ + k (D(−κ) = conj D(κ) folds the integral onto κ > 0).

// Gauss–Kronrod 7/15 (QUADPACK qk15) on [a, b], with its error estimate.
struct Estimate {
  double value, error;
};
Estimate gauss_kronrod_15(const std::function<double(double)>& f, double a, double b) {
  static constexpr double xk[8] = {
      0.991455371120812639, 0.949107912342758525, 0.864864423359769073, 0.741531185599394440,
      0.586087235467691130, 0.405845151377397167, 0.207784955007898468, 0.0};
  static constexpr double wk[8] = {0.022935322010529225, 0.063092092629978553, 0.104790010322250184,
                                   0.140653259715525919, 0.169004726639267903, 0.190350578064785410,
                                   0.204432940075298892, 0.209482141084727828};
  static constexpr double wg[4] = {0.129484966168869693, 0.279705391489276668, 0.381830050505118945,
                                   0.417959183673469388};  // Gauss 7 at xk[1], xk[3], xk[5], xk[7]
  const double c = 0.5 * (a + b), r = 0.5 * (b - a);
  const double f0 = f(c);
  double kronrod = wk[7] * f0, gauss = wg[3] * f0;
  for (int j = 0; j < 7; ++j) {
    const double pair = f(c - r * xk[j]) + f(c + r * xk[j]);
    kronrod += wk[j] * pair;
    if (j % 2 == 1) gauss += wg[j / 2] * pair;
  }
  return {r * kronrod, std::abs(r * (kronrod - gauss))};
}

// Bisects until the Kronrod–Gauss difference meets the tolerance; the depth
// cap only guards against a tolerance below round-off (never reached here).
double adaptive_integral(const std::function<double(double)>& f, double a, double b, double tolerance,
                         int depth = 0) {
  const Estimate whole = gauss_kronrod_15(f, a, b);
  if (whole.error <= tolerance || depth == 16) return whole.value;
  const double m = 0.5 * (a + b);
  return adaptive_integral(f, a, m, 0.5 * tolerance, depth + 1) +
         adaptive_integral(f, m, b, 0.5 * tolerance, depth + 1);
}

double fourier_quadrature(const BeamProperties& p, double speed, double xi) {
  const double ei = p.bending_stiffness(), rho_a = p.mass_per_length;
  const auto integrand = [&](double kappa) {
    const Complex d(ei * std::pow(kappa, 4) - rho_a * speed * speed * kappa * kappa + p.bed_stiffness,
                    -p.bed_damping * speed * kappa);
    return (std::exp(Complex(0.0, kappa * xi)) / d).real();
  };
  const double beta = beta_of(p);
  const double w_static = 1.0 / (8.0 * ei * std::pow(beta, 3));
  // Panels of β/4 resolve the decay length and e^{iκξ} for |ξ| ≤ 10/β. The
  // integrand falls as 1/(EI κ⁴), so the tail beyond K = 2000β is below
  // 1/(3π EI K³) ≈ 1e-10 w_static; 8000 panels at 1e-13 w_static each add
  // at most 1e-9 w_static (the Kronrod–Gauss difference overestimates).
  const double panel = 0.25 * beta, kappa_max = 2000.0 * beta;
  double sum = 0.0;
  for (double a = 0.0; a < kappa_max; a += panel)
    sum += adaptive_integral(integrand, a, a + panel, 1e-13 * w_static);
  return sum / std::numbers::pi;
}

// The quadrature itself, at V = 0 against the static closed form (eq. 2.13).
TEST(MovingLoadClosedForm, QuadratureReproducesTheStaticProfile) {
  const BeamProperties p = undamped();
  const double beta = beta_of(p), w0 = 1.0 / (8.0 * p.bending_stiffness() * std::pow(beta, 3));
  for (double xi : {0.0, 0.7, -2.5}) {
    const double expected =
        w0 * std::exp(-beta * std::abs(xi)) * (std::cos(beta * xi) + std::sin(beta * std::abs(xi)));
    EXPECT_NEAR(fourier_quadrature(p, 0.0, xi), expected, 1e-8 * w0) << "xi = " << xi;
  }
}

// V = 0: w(ξ) = F/(8EIβ³) e^{−β|ξ|} (cos βξ + sin β|ξ|) (Hetényi).
TEST(MovingLoadClosedForm, StaticLimitIsHetenyi) {
  const BeamProperties p = undamped();
  const MovingLoadSteadyState steady(p, 0.0);
  const double beta = beta_of(p), w0 = 1.0 / (8.0 * p.bending_stiffness() * std::pow(beta, 3));
  // Residues of four O(1) roots: round-off only.
  EXPECT_NEAR(steady.compliance(0.0), w0, 1e-13 * w0);
  for (double xi = -8.0; xi <= 8.0; xi += 0.37) {
    const double expected =
        w0 * std::exp(-beta * std::abs(xi)) * (std::cos(beta * xi) + std::sin(beta * std::abs(xi)));
    EXPECT_NEAR(steady.compliance(xi), expected, 1e-12 * w0) << "xi = " << xi;
  }
  // Damping does nothing without motion: the c V w' term vanishes.
  EXPECT_NEAR(MovingLoadSteadyState(BeamProperties{}, 0.0).compliance(0.9), steady.compliance(0.9),
              1e-13 * w0);
}

TEST(MovingLoadClosedForm, MovingDampedLoadMatchesFourierQuadrature) {
  const BeamProperties p;
  const double v_cr = critical_speed(p);
  std::printf("[measured] critical speed %.2f m/s\n", v_cr);
  for (double speed : {83.333, 300.0, v_cr, 1.3 * v_cr}) {
    const MovingLoadSteadyState steady(p, speed);
    const double w0 = std::abs(steady.compliance(0.0));
    for (double xi : {-6.0, -1.3, -0.2, 0.0, 0.2, 1.3, 6.0}) {
      // Quadrature accuracy ~1e-10 of the static deflection (see fourier_quadrature).
      EXPECT_NEAR(steady.compliance(xi), fourier_quadrature(p, speed, xi), 1e-8 * w0)
          << "V = " << speed << ", xi = " << xi;
    }
  }
}

// Undamped, below critical: w(0) = F/(8EIβ³) / sqrt(1 − (V/v_cr)²), from
// ∫dx/(x⁴ + p x² + q) = π / (sqrt(q) sqrt(2 sqrt(q) + p)) with the scaled D.
TEST(MovingLoadClosedForm, UndampedDeflectionGrowsTowardCriticalSpeed) {
  const BeamProperties p = undamped();
  const double v_cr = critical_speed(p), beta = beta_of(p);
  const double w0 = 1.0 / (8.0 * p.bending_stiffness() * std::pow(beta, 3));
  for (double alpha : {0.1, 0.5, 0.9, 0.99, 0.999}) {
    const double expected = w0 / std::sqrt(1.0 - alpha * alpha);
    // Near critical two roots approach the real axis and each other: their
    // residues cancel to (1 − α)^(1/2), so round-off grows as ε/(1 − α).
    EXPECT_NEAR(MovingLoadSteadyState(p, alpha * v_cr).compliance(0.0), expected,
                1e-12 / (1.0 - alpha) * expected)
        << "V/v_cr = " << alpha;
  }
  EXPECT_THROW(MovingLoadSteadyState(p, v_cr), InputError);
  EXPECT_THROW(MovingLoadSteadyState(p, 1.2 * v_cr), InputError);
}

// Toward v_cr the undamped deflection grows without bound; the bed damping
// keeps it finite, below the undamped value and above the static one.
TEST(MovingLoadClosedForm, DampingBoundsTheDeflectionNearCriticalSpeed) {
  const BeamProperties damped;
  const double v_cr = critical_speed(damped);
  const double w_static = std::abs(MovingLoadSteadyState(damped, 0.0).compliance(0.0));
  for (double alpha : {0.9, 0.99, 0.999}) {
    const double w_damped = std::abs(MovingLoadSteadyState(damped, alpha * v_cr).compliance(0.0));
    const double w_undamped = std::abs(MovingLoadSteadyState(undamped(), alpha * v_cr).compliance(0.0));
    EXPECT_LT(w_damped, w_undamped) << "V/v_cr = " << alpha;
    EXPECT_GT(w_damped, w_static) << "V/v_cr = " << alpha;
  }
  const double w_critical = std::abs(MovingLoadSteadyState(damped, v_cr).compliance(0.0));
  std::printf("[measured] damped beam (c = %.3g N s/m^2) at v_cr: w(0) = %.3f x static\n", damped.bed_damping,
              w_critical / w_static);
  EXPECT_TRUE(std::isfinite(w_critical));
  EXPECT_GT(w_critical, w_static);
}

// The bed damping drags the deflection bowl behind the load (ξ < 0): the
// material moves through the load in −x.
TEST(MovingLoadClosedForm, DampingShiftsTheBowlBehindTheLoad) {
  const MovingLoadSteadyState steady(BeamProperties{}, 83.333);
  EXPECT_GT(steady.compliance(-0.3), steady.compliance(0.3));
  const auto& kappa = steady.wavenumbers();
  EXPECT_GT(kappa[0].imag(), 0.0);
  EXPECT_GT(kappa[1].imag(), 0.0);
  EXPECT_LT(kappa[2].imag(), 0.0);
  EXPECT_LT(kappa[3].imag(), 0.0);
}

TEST(MovingLoadClosedForm, ProfileGridHoldsTheContactPoint) {
  const MovingLoadSteadyState steady(BeamProperties{}, 83.333);
  const MovingLoadProfile profile = moving_load_profile(steady, -56.1e3, 5.0, 11);
  ASSERT_EQ(profile.xi.size(), 11);
  EXPECT_EQ(profile.xi(5), 0.0);
  EXPECT_DOUBLE_EQ(profile.xi(0), -5.0);
  EXPECT_DOUBLE_EQ(profile.xi(10), 5.0);
  EXPECT_EQ(profile.w(5), profile.contact_displacement);
  EXPECT_LT(profile.contact_displacement, 0.0);  // a downward load pushes the rail down
  EXPECT_THROW(moving_load_profile(steady, 1.0, 5.0, 10), InputError);
  EXPECT_THROW(moving_load_profile(steady, 1.0, 0.0, 11), InputError);
}

TEST(MovingLoadClosedForm, RejectsABeamWithoutFoundation) {
  BeamProperties p;
  p.bed_stiffness = 0.0;
  EXPECT_THROW(MovingLoadSteadyState(p, 10.0), InputError);
}

}  // namespace
}  // namespace railmodal::modal
