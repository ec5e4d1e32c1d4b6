// Newmark average acceleration (docs/integrators.md §4.5): second-order
// convergence against the closed form and its known period elongation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "solver/integrators.hpp"
#include "solver_test_support.hpp"

namespace railmodal::solver {
namespace {

using test::Oscillator;

constexpr double two_pi = 2.0 * std::numbers::pi;

// Damped 5 Hz oscillator under sin(2 pi 3 t) from a non-zero initial
// displacement and velocity (so the consistent initial acceleration (4.17)
// matters), h = 10 ms .. 1.25 ms (omega h = 0.31 .. 0.04).
TEST(Newmark, SecondOrderConvergence) {
  const Oscillator o{two_pi * 5.0, 0.05};
  const double w = two_pi * 3.0, q0 = 0.02, v0 = -0.5;
  const LoadFunction load = [w](double t, VectorXd& f) { f(0) = std::sin(w * t) + 0.5; };
  const InitialState initial{VectorXd::Constant(1, q0), VectorXd::Constant(1, v0)};
  const auto exact = [&](double t) {
    return test::sine_response(o, 1.0, w, t) + test::ramp_response(o, 0.5, 0.0, t) +
           test::free_response(o, q0, v0, t);
  };
  std::vector<double> errors;
  for (int level = 0; level < 4; ++level) {
    const double h = 0.01 / (1 << level);
    const auto r = integrate_newmark(test::oscillator_system(o), load, {2.0, h, 0.01}, initial);
    errors.push_back(test::max_relative_error(r, 0, exact));
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), 2.0, 0.1);
    std::printf("Newmark observed order %.3f (error %.3e)\n", std::log2(errors[i - 1] / errors[i]),
                errors[i]);
  }
}

// Free undamped vibration q = cos(omega t): the trapezoidal rule keeps the
// amplitude and lengthens the period by (omega h)^2 / 12 + O((omega h)^4).
// The period is read from the zero crossings over 40 periods (linear
// interpolation at a crossing, where the curvature vanishes, locates it to
// ~(omega h)^2 h / 6, i.e. a relative period error ~1e-6, 0.1% of the
// elongation); 1% covers the O((omega h)^4) term (0.3% at omega h = 0.2).
double measured_period(double omega, double h) {
  const DenseSecondOrderSystem system(MatrixXd(), MatrixXd::Zero(1, 1),
                                      MatrixXd::Constant(1, 1, omega * omega), MatrixXd::Zero(1, 1),
                                      MatrixXd::Ones(1, 1));
  const double period = two_pi / omega;
  const auto r = integrate_newmark(system, [](double, VectorXd&) {}, {41.0 * period, h, h},
                                   {VectorXd::Ones(1), VectorXd()});
  std::vector<double> crossings;
  for (Index i = 1; i < r.time.size(); ++i) {
    const double a = r.outputs(0, i - 1), b = r.outputs(0, i);
    if (a > 0.0 && b <= 0.0) crossings.push_back(r.time(i - 1) + h * a / (a - b));
  }
  EXPECT_GE(crossings.size(), 40u);
  // No amplitude decay after 40 periods: the troughs are sampled within
  // (omega h)^2 / 8 of -1.
  EXPECT_NEAR(r.outputs.rightCols(r.time.size() / 2).minCoeff(), -1.0, 0.25 * omega * omega * h * h);
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(Newmark, PeriodElongation) {
  const double omega = two_pi * 4.0;
  for (double omega_h : {0.1, 0.2}) {
    const double elongation = measured_period(omega, omega_h / omega) * omega / two_pi - 1.0;
    EXPECT_NEAR(elongation / (omega_h * omega_h / 12.0), 1.0, 0.01) << "omega h = " << omega_h;
    // and the trapezoidal rule's exact discrete dispersion (4.18) to 0.1%
    const double exact = omega_h / (2.0 * std::atan(omega_h / 2.0)) - 1.0;
    EXPECT_NEAR(elongation / exact, 1.0, 1e-3) << "omega h = " << omega_h;
    std::printf("Newmark omega h = %.1f: period elongation %.6e, (omega h)^2/12 = %.6e\n", omega_h,
                elongation, omega_h * omega_h / 12.0);
  }
}

// A free mass under a constant force: average acceleration is exact for
// constant acceleration, q = F t^2 / 2 (K singular, C zero).
TEST(Newmark, FreeMassUnderConstantLoadIsExact) {
  const DenseSecondOrderSystem system(MatrixXd(), MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1),
                                      MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1));
  const auto r = integrate_newmark(system, test::ramp_load(3.0, 0.0), {1.0, 1e-3, 1e-2});
  EXPECT_LT(test::max_relative_error(r, 0, [](double t) { return 1.5 * t * t; }), 1e-13);
  EXPECT_EQ(r.steps, 1000);
  EXPECT_EQ(r.load_evaluations, 1001);
}

}  // namespace
}  // namespace railmodal::solver
