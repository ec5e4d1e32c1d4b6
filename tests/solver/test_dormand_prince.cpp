// Adaptive Dormand-Prince 5(4) with ode45's controls (docs/integrators.md
// §4.6): agreement with the closed form, tolerance proportionality and
// 5th-order behaviour, ode45's initial step rule, dense output.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/integrators.hpp"
#include "solver_test_support.hpp"

namespace railmodal::solver {
namespace {

using test::Oscillator;

constexpr double two_pi = 2.0 * std::numbers::pi;
const Oscillator oscillator{two_pi * 5.0, 0.05};
const double forcing = two_pi * 3.0;

IntegrationResult run(double rtol, double atol, const TimeGrid& grid = {2.0, 0.0, 0.01}) {
  DormandPrinceOptions options;
  options.relative_tolerance = rtol;
  options.absolute_tolerance = atol;
  const LoadFunction load = [](double t, VectorXd& f) { f(0) = 100.0 * std::sin(forcing * t); };
  return integrate_dormand_prince(test::oscillator_system(oscillator), load, grid, options);
}

double error_of(const IntegrationResult& r) {
  return test::max_relative_error(
      r, 0, [](double t) { return test::sine_response(oscillator, 100.0, forcing, t); });
}

// At RelTol 1e-10 the local errors are ~1e-10 of the state; accumulated over
// ~1000 steps and through the 4th-order interpolant the output stays within
// 1e-8 of the closed form.
TEST(DormandPrince, TightToleranceMatchesClosedForm) {
  const auto r = run(1e-10, 1e-12);
  EXPECT_LT(error_of(r), 1e-8);
  EXPECT_EQ(r.time.size(), 201);
  EXPECT_EQ(r.load_evaluations, 1 + 6 * (r.steps + r.rejected_steps));  // FSAL: 6 new stages per attempt
}

// Error per unit step control with local extrapolation: the global error is
// proportional to the tolerance (slope 1 in log-log) and, since h ~ tol^(1/5),
// falls as steps^-5. AbsTol is tiny so RelTol alone drives the steps.
TEST(DormandPrince, ToleranceProportionalityAndFifthOrder) {
  std::vector<double> log_tol, log_error, log_steps;
  for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
    const auto r = run(rtol, 1e-14);
    log_tol.push_back(std::log(rtol));
    log_error.push_back(std::log(error_of(r)));
    log_steps.push_back(std::log(static_cast<double>(r.steps)));
  }
  const auto slope = [](const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  };
  const double error_vs_tol = slope(log_tol, log_error), error_vs_steps = slope(log_steps, log_error);
  std::printf("DP5: d log(error)/d log(RelTol) = %.3f, d log(error)/d log(steps) = %.3f\n", error_vs_tol,
              error_vs_steps);
  EXPECT_NEAR(error_vs_tol, 1.0, 0.15);
  EXPECT_NEAR(error_vs_steps, -5.0, 0.6);
}

// ode45's first step (4.22): absh = min(hmax, |tspan(2) - tspan(1)|),
// reduced to 1/rh with rh = ||f0 ./ max(|y0|, AbsTol/RelTol)||_inf /
// (0.8 RelTol^(1/5)). From rest under F = 100 sin(w t) + 7 (sum below),
// f0 = [0; 7], y0 = 0.
TEST(DormandPrince, InitialStepFollowsOde45) {
  DormandPrinceOptions options;  // RelTol 1e-3, AbsTol 1e-6
  const LoadFunction load = [](double t, VectorXd& f) { f(0) = 100.0 * std::sin(forcing * t) + 7.0; };
  const auto r =
      integrate_dormand_prince(test::oscillator_system(oscillator), load, {2.0, 0.0, 0.01}, options);
  const double threshold = 1e-6 / 1e-3;
  const double rh = (7.0 / threshold) / (0.8 * std::pow(1e-3, 0.2));
  EXPECT_DOUBLE_EQ(r.diagnostics["initial_step"].get<double>(), std::min(0.01, 1.0 / rh));
  EXPECT_DOUBLE_EQ(r.diagnostics["max_step"].get<double>(), 0.2);  // a tenth of the interval
  EXPECT_LE(r.diagnostics["largest_step"].get<double>(), 0.2);
}

// The outputs on the fixed grid come from the continuous extension, so
// refining the output grid does not change the steps taken, and samples
// shared by both grids agree (to the interpolant's rounding).
TEST(DormandPrince, DenseOutputDoesNotChangeSteps) {
  const auto coarse = run(1e-6, 1e-9, {2.0, 0.0, 0.01});
  const auto fine = run(1e-6, 1e-9, {2.0, 0.0, 0.01 / 7.0});
  // Same steps need the same initial step: set it explicitly (ode45 derives it from the first interval).
  const auto coarse_h = run(1e-6, 1e-9, {2.0, 1e-3, 0.01});
  const auto fine_h = run(1e-6, 1e-9, {2.0, 1e-3, 0.01 / 7.0});
  EXPECT_EQ(coarse_h.steps, fine_h.steps);
  EXPECT_EQ(coarse_h.rejected_steps, fine_h.rejected_steps);
  for (Index i = 0; i < coarse_h.time.size(); ++i)
    EXPECT_NEAR(coarse_h.outputs(0, i), fine_h.outputs(0, 7 * i), 1e-14);
  EXPECT_LT(error_of(coarse), 1e-4);
  EXPECT_EQ(fine.time.size(), 1401);
}

TEST(DormandPrince, DefaultsReproduceOde45ControlsAtLooseTolerance) {
  const auto r = run(1e-3, 1e-6);
  EXPECT_DOUBLE_EQ(r.diagnostics["relative_tolerance"].get<double>(), 1e-3);
  EXPECT_DOUBLE_EQ(r.diagnostics["absolute_tolerance"].get<double>(), 1e-6);
  EXPECT_LT(error_of(r), 0.05);  // ode45 at its defaults: percent-level accuracy
}

}  // namespace
}  // namespace railmodal::solver
