// Decoupled exponential integrator (docs/integrators.md §4.2-§4.4) against
// closed-form responses written out in solver_test_support.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "common/error.hpp"
#include "solver/integrators.hpp"
#include "solver_test_support.hpp"

namespace railmodal::solver {
namespace {

using test::Oscillator;

constexpr double two_pi = 2.0 * std::numbers::pi;

DecoupledOptions with_hold(LoadHold hold) {
  DecoupledOptions options;
  options.hold = hold;
  return options;
}

// 1000 steps of 1 ms on a 10 Hz oscillator (omega h = 0.063). An exact
// update accumulates only rounding, ~1000 x a few eps ~ 1e-13 of the
// response; 1e-12 leaves margin and is 8 orders below any discretisation
// error at this step (checked by ZohIsNotExactForRamp).
constexpr double exact_tolerance = 1e-12;
const TimeGrid sdof_grid{1.0, 1e-3, 5e-3};

struct SdofCase {
  const char* name;
  double zeta;
};

void PrintTo(const SdofCase& c, std::ostream* os) {
  *os << c.name << " damping, zeta = " << c.zeta;
}

class DecoupledSdof : public ::testing::TestWithParam<SdofCase> {};

TEST_P(DecoupledSdof, ZohIsExactForConstantLoad) {
  const Oscillator o{two_pi * 10.0, GetParam().zeta};
  const auto r = integrate_decoupled(test::oscillator_system(o), test::ramp_load(3.0, 0.0), sdof_grid,
                                     with_hold(LoadHold::zero_order));
  EXPECT_LT(test::max_relative_error(r, 0, [&](double t) { return test::ramp_response(o, 3.0, 0.0, t); }),
            exact_tolerance);
}

TEST_P(DecoupledSdof, FohIsExactForRampLoad) {
  const Oscillator o{two_pi * 10.0, GetParam().zeta};
  const auto r = integrate_decoupled(test::oscillator_system(o), test::ramp_load(1.0, 40.0), sdof_grid,
                                     with_hold(LoadHold::first_order));
  EXPECT_LT(test::max_relative_error(r, 0, [&](double t) { return test::ramp_response(o, 1.0, 40.0, t); }),
            exact_tolerance);
  EXPECT_EQ(r.steps, 1000);
  EXPECT_EQ(r.load_evaluations, 1001);
  EXPECT_EQ(r.time.size(), 201);
}

TEST_P(DecoupledSdof, ZohIsNotExactForRamp) {  // the tolerance above discriminates
  const Oscillator o{two_pi * 10.0, GetParam().zeta};
  const auto r = integrate_decoupled(test::oscillator_system(o), test::ramp_load(1.0, 40.0), sdof_grid,
                                     with_hold(LoadHold::zero_order));
  EXPECT_GT(test::max_relative_error(r, 0, [&](double t) { return test::ramp_response(o, 1.0, 40.0, t); }),
            1e-4);
}

INSTANTIATE_TEST_SUITE_P(Damping, DecoupledSdof,
                         ::testing::Values(SdofCase{"under", 0.05}, SdofCase{"critical", 1.0},
                                           SdofCase{"over", 2.5}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(DecoupledDiagnostics, CriticalDampingIsDefectiveAndIntegratedAsBlock) {
  const Oscillator o{two_pi * 10.0, 1.0};
  const auto r = integrate_decoupled(test::oscillator_system(o), test::ramp_load(1.0, 0.0), sdof_grid, {});
  const auto& d = r.diagnostics;
  EXPECT_EQ(d["eigenvalues"]["defective"], 2) << d.dump(2);
  EXPECT_EQ(d["exact_block"]["size"], 2);
  EXPECT_EQ(d["decoupled_coordinates"], 0);
  const auto under =
      integrate_decoupled(test::oscillator_system({o.omega, 0.05}), test::ramp_load(1.0, 0.0), sdof_grid, {});
  EXPECT_EQ(under.diagnostics["eigenvalues"]["complex_pairs"], 1);
  EXPECT_EQ(under.diagnostics["exact_block"]["size"], 0);
  const auto over =
      integrate_decoupled(test::oscillator_system({o.omega, 2.5}), test::ramp_load(1.0, 0.0), sdof_grid, {});
  EXPECT_EQ(over.diagnostics["eigenvalues"]["real"], 2);
  EXPECT_EQ(over.diagnostics["eigenvalues"]["overdamped_real_pairs"], 1);
}

// Nearly critical damping, zeta = 1 - delta: the pair splits by
// 2 omega sqrt(2 delta) and its condition is 1 / sqrt(2 delta) (4.10). At
// delta = 1e-10 (condition 7e4) it stays decoupled; the refined rows (4.4)
// bound the loss by ~kappa eps omega t ~ 1e-9 (unrefined left-eigenvector
// rows lose kappa^2 eps: 6e-7 here). At delta = 1e-14 (7e6 > 1e6) it moves
// to the exact block. The response differs from the critical one by O(delta).
TEST(DecoupledDiagnostics, NearlyCriticalDampingStaysAccurate) {
  const Oscillator critical{two_pi * 10.0, 1.0};
  for (const auto& [delta, defective] : {std::pair{1e-10, 0}, std::pair{1e-14, 2}}) {
    const Oscillator o{critical.omega, 1.0 - delta};
    const auto r = integrate_decoupled(test::oscillator_system(o), test::ramp_load(1.0, 40.0), sdof_grid, {});
    const double error =
        test::max_relative_error(r, 0, [&](double t) { return test::ramp_response(critical, 1.0, 40.0, t); });
    EXPECT_LT(error, 1e-9) << "delta " << delta;
    std::printf("zeta = 1 - %.0e: error %.2e, eigenvalue condition %s\n", delta, error,
                r.diagnostics["max_eigenvalue_condition"].dump().c_str());
    EXPECT_EQ(r.diagnostics["eigenvalues"]["defective"], defective) << r.diagnostics.dump(2);
  }
}

// Observed order of accuracy over h, h/2, h/4, h/8 on F = sin(2 pi 3 t) for
// a 5 Hz oscillator (Omega h = 0.19 .. 0.024): FOH interpolates the load
// linearly (error O(h^2)), ZOH holds it (O(h)).
std::vector<double> observed_orders(LoadHold hold) {
  const Oscillator o{two_pi * 5.0, 0.05};
  const double w = two_pi * 3.0;
  const LoadFunction load = [w](double t, VectorXd& f) { f(0) = std::sin(w * t); };
  std::vector<double> errors, orders;
  for (int level = 0; level < 4; ++level) {
    const double h = 0.01 / (1 << level);
    const auto r = integrate_decoupled(test::oscillator_system(o), load, {2.0, h, 0.01}, with_hold(hold));
    errors.push_back(
        test::max_relative_error(r, 0, [&](double t) { return test::sine_response(o, 1.0, w, t); }));
    if (level == 0) continue;
    orders.push_back(std::log2(errors[level - 1] / errors[level]));
    std::printf("%s observed order %.3f (error %.3e)\n", hold == LoadHold::first_order ? "FOH" : "ZOH",
                orders.back(), errors.back());
  }
  return orders;
}

TEST(DecoupledConvergence, FohIsSecondOrderOnSmoothLoad) {
  for (double order : observed_orders(LoadHold::first_order)) EXPECT_NEAR(order, 2.0, 0.1);
}

TEST(DecoupledConvergence, ZohIsFirstOrderOnSmoothLoad) {
  for (double order : observed_orders(LoadHold::zero_order)) EXPECT_NEAR(order, 1.0, 0.1);
}

// Two identical oscillators and a third one, mixed by a random rotation Q:
// an exactly repeated, semisimple eigenvalue pair whose eigenvectors LAPACK
// may return in any basis of the plane. Modal closed form: eta = Q q.
TEST(DecoupledRepeated, IdenticalOscillatorsClusterAndStayExact) {
  const Oscillator first{two_pi * 8.0, 0.03}, third{two_pi * 13.0, 0.03};
  const MatrixXd q = test::random_orthogonal(3, 7);
  const VectorXd omega = (VectorXd(3) << first.omega, first.omega, third.omega).finished();
  const MatrixXd k = q.transpose() * omega.cwiseAbs2().asDiagonal() * q;
  const MatrixXd c = q.transpose() * (2.0 * 0.03 * omega).asDiagonal() * q;
  const MatrixXd b = MatrixXd::Identity(3, 1);
  const DenseSecondOrderSystem system(MatrixXd(), c, k, b, MatrixXd::Identity(3, 3));
  const auto r = integrate_decoupled(system, test::ramp_load(2.0, 30.0), sdof_grid, {});
  const VectorXd modal_load = q * b.col(0);
  for (Index dof = 0; dof < 3; ++dof) {
    const auto exact = [&](double t) {
      double value = 0;
      for (Index m = 0; m < 3; ++m)
        value +=
            q(m, dof) * test::ramp_response({omega(m), 0.03}, 2.0 * modal_load(m), 30.0 * modal_load(m), t);
      return value;
    };
    EXPECT_LT(test::max_relative_error(r, dof, exact), exact_tolerance) << "dof " << dof;
  }
  const auto& clusters = r.diagnostics["clusters"];
  ASSERT_EQ(clusters.size(), 1u) << r.diagnostics.dump(2);
  EXPECT_EQ(clusters[0]["size"], 2);
  EXPECT_FALSE(clusters[0]["exact_block"].get<bool>());
  EXPECT_NEAR(clusters[0]["eigenvalue"][1].get<double>(), first.omega * std::sqrt(1 - 0.03 * 0.03), 1e-9);
  EXPECT_LT(r.diagnostics["biorthogonality_residual"].get<double>(), 1e-12);
}

// A free mass (K and C zero on it: Jordan block at 0) mixed with an
// oscillator by a rotation, under a constant force: the free modal
// coordinate follows F t^2 / 2 exactly (the exact block), the other the step
// response.
TEST(DecoupledRigidBody, FreeMassUnderConstantLoadIsExact) {
  const Oscillator oscillator{two_pi * 6.0, 0.1};
  const MatrixXd q = test::random_orthogonal(2, 11);
  const VectorXd omega = (VectorXd(2) << 0.0, oscillator.omega).finished();
  const VectorXd zeta = (VectorXd(2) << 0.0, oscillator.zeta).finished();
  const MatrixXd k = q.transpose() * omega.cwiseAbs2().asDiagonal() * q;
  const MatrixXd c = q.transpose() * (2.0 * zeta.cwiseProduct(omega)).asDiagonal() * q;
  const DenseSecondOrderSystem system(MatrixXd(), c, k, MatrixXd::Identity(2, 1), MatrixXd::Identity(2, 2));
  const double force = 5.0;
  const auto r = integrate_decoupled(system, test::ramp_load(force, 0.0), sdof_grid, {});
  for (Index dof = 0; dof < 2; ++dof) {
    const auto exact = [&](double t) {
      return q(0, dof) * test::ramp_response({0.0, 0.0}, force * q(0, 0), 0.0, t) +
             q(1, dof) * test::ramp_response(oscillator, force * q(1, 0), 0.0, t);
    };
    EXPECT_LT(test::max_relative_error(r, dof, exact), exact_tolerance) << "dof " << dof;
  }
  const auto& d = r.diagnostics;
  EXPECT_EQ(d["eigenvalues"]["zero"], 2) << d.dump(2);
  EXPECT_EQ(d["eigenvalues"]["defective"], 2);
  EXPECT_EQ(d["exact_block"]["size"], 2);
  EXPECT_EQ(d["decoupled_coordinates"], 1);
}

// The same free mass beside the oscillator without the rotation: two uncoupled blocks (4.2a), the free
// mass's Jordan block the exact block of the first, placed by the direct sum beside the second's pair.
TEST(DecoupledRigidBody, FreeMassBesideAnUncoupledOscillatorIsExact) {
  const Oscillator oscillator{two_pi * 6.0, 0.1};
  const MatrixXd k = (VectorXd(2) << 0.0, oscillator.omega * oscillator.omega).finished().asDiagonal();
  const MatrixXd c = (VectorXd(2) << 0.0, 2.0 * oscillator.zeta * oscillator.omega).finished().asDiagonal();
  const DenseSecondOrderSystem system(MatrixXd(), c, k, MatrixXd::Ones(2, 1), MatrixXd::Identity(2, 2));
  const double force = 5.0;
  const auto r = integrate_decoupled(system, test::ramp_load(force, 0.0), sdof_grid, {});
  EXPECT_LT(test::max_relative_error(r, 0, [&](double t) { return force * t * t / 2.0; }), exact_tolerance);
  EXPECT_LT(test::max_relative_error(
                r, 1, [&](double t) { return test::ramp_response(oscillator, force, 0.0, t); }),
            exact_tolerance);
  const auto& d = r.diagnostics;
  EXPECT_EQ(d["uncoupled_blocks"], nlohmann::json({2, 2})) << d.dump(2);
  EXPECT_EQ(d["eigenvalues"]["zero"], 2);
  EXPECT_EQ(d["exact_block"]["size"], 2);
  EXPECT_EQ(d["decoupled_coordinates"], 1);
}

// A free mass with damping (the spin with bearing friction): a simple zero
// eigenvalue, decoupled and exact through the phi series at z = 0:
// q = F/c t - F/c^2 (1 - e^{-c t}).
TEST(DecoupledRigidBody, DampedFreeMassHasSimpleZeroEigenvalue) {
  const double damping = 4.0, force = 2.0;
  const DenseSecondOrderSystem system(MatrixXd(), MatrixXd::Constant(1, 1, damping), MatrixXd::Zero(1, 1),
                                      MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1));
  const auto r = integrate_decoupled(system, test::ramp_load(force, 0.0), sdof_grid, {});
  const auto exact = [&](double t) {
    return force / damping * t - force / (damping * damping) * (1.0 - std::exp(-damping * t));
  };
  EXPECT_LT(test::max_relative_error(r, 0, exact), exact_tolerance);
  EXPECT_EQ(r.diagnostics["eigenvalues"]["zero"], 1) << r.diagnostics.dump(2);
  EXPECT_EQ(r.diagnostics["eigenvalues"]["defective"], 0);
}

// Random (seeded) coupled, non-symmetric system: modal stiffness plus a small
// circulatory part, modal damping plus a gyroscopic (skew) part, as the
// moving-frame rail gives. Under a ramp load FOH is exact, so the decoupled
// result must agree with Dormand-Prince at tight tolerance to that
// tolerance's accuracy (1e-10 relative steps -> ~1e-9 globally).
DenseSecondOrderSystem gyroscopic_system(Index n, unsigned seed) {
  const VectorXd omega = two_pi * VectorXd::LinSpaced(n, 5.0, 40.0);
  const MatrixXd skew = test::random_matrix(n, n, seed);
  const MatrixXd circulatory = test::random_matrix(n, n, seed + 1);
  const MatrixXd k = MatrixXd(omega.cwiseAbs2().asDiagonal()) + 20.0 * circulatory;
  const MatrixXd c = MatrixXd((0.04 * omega).asDiagonal()) + 3.0 * (skew - skew.transpose());
  return DenseSecondOrderSystem(MatrixXd(), c, k, test::random_matrix(n, 2, seed + 2),
                                test::random_matrix(3, n, seed + 3));
}

TEST(DecoupledCoupled, GyroscopicSystemMatchesTightDormandPrince) {
  const auto system = gyroscopic_system(8, 21);
  const LoadFunction load = [](double t, VectorXd& f) { f << 1.0 + 30.0 * t, -2.0 + 5.0 * t; };
  const InitialState initial{test::random_matrix(8, 1, 5), test::random_matrix(8, 1, 6)};
  const TimeGrid grid{0.5, 1e-3, 2e-3};
  const auto decoupled = integrate_decoupled(system, load, grid, {}, initial);
  DormandPrinceOptions tight;
  tight.relative_tolerance = 1e-11;
  tight.absolute_tolerance = 1e-14;
  const auto reference = integrate_dormand_prince(system, load, grid, tight, initial);
  for (Index row = 0; row < 3; ++row)
    EXPECT_LT(discrepancy(test::output_series(decoupled, row), test::output_series(reference, row)), 1e-8)
        << "output " << row;
  const auto& d = decoupled.diagnostics;
  EXPECT_EQ(d["eigenvalues"]["complex_pairs"], 8) << d.dump(2);
  EXPECT_LT(d["biorthogonality_residual"].get<double>(), 1e-12);
  EXPECT_LT(d["eigen_residual"].get<double>(), 1e-12);
}

// The reference study's W = pinv(V_kept) (4.14) equals the biorthonormal
// left rows iff the kept eigenvectors are orthogonal to their conjugates:
// true for a normal state matrix, [[0, I], [-I, -G]] with G skew, false for
// an ordinary damped modal system with omega != 1.
IntegrationResult with_inverse(const SecondOrderSystem& system, ProjectionInverse inverse) {
  DecoupledOptions options;
  options.inverse = inverse;
  const InitialState initial{VectorXd::Ones(system.size()), VectorXd()};
  return integrate_decoupled(system, test::ramp_load(1.0, 3.0), {2.0, 1e-3, 1e-2}, options, initial);
}

TEST(DecoupledPseudoinverse, AgreesForNormalStateMatrix) {
  const MatrixXd g = test::random_matrix(3, 3, 31);
  const DenseSecondOrderSystem system(MatrixXd(), g - g.transpose(), MatrixXd::Identity(3, 3),
                                      MatrixXd::Identity(3, 1), MatrixXd::Identity(3, 3));
  const auto left = with_inverse(system, ProjectionInverse::left_eigenvectors);
  const auto pinv = with_inverse(system, ProjectionInverse::pseudoinverse);
  for (Index row = 0; row < 3; ++row)
    EXPECT_LT(discrepancy(test::output_series(pinv, row), test::output_series(left, row)), 1e-12);
  EXPECT_LT(pinv.diagnostics["biorthogonality_residual"].get<double>(), 1e-12);
}

TEST(DecoupledPseudoinverse, DiffersForNonNormalStateMatrix) {
  const VectorXd omega = (VectorXd(3) << 2.0, 5.0, 9.0).finished();
  const DenseSecondOrderSystem system(MatrixXd(), MatrixXd((0.1 * omega).asDiagonal()),
                                      MatrixXd(omega.cwiseAbs2().asDiagonal()), MatrixXd::Identity(3, 1),
                                      MatrixXd::Identity(3, 3));
  const auto left = with_inverse(system, ProjectionInverse::left_eigenvectors);
  const auto pinv = with_inverse(system, ProjectionInverse::pseudoinverse);
  const double difference = discrepancy(test::output_series(pinv, 2), test::output_series(left, 2));
  EXPECT_GT(difference, 0.1);
  EXPECT_GT(pinv.diagnostics["biorthogonality_residual"].get<double>(), 0.1);
  EXPECT_LT(left.diagnostics["biorthogonality_residual"].get<double>(), 1e-12);
  std::printf("pseudoinverse vs left eigenvectors, non-normal: discrepancy %.3g\n", difference);
}

TEST(DecoupledInput, RejectsOutputIntervalNotMultipleOfStep) {
  EXPECT_THROW(integrate_decoupled(test::oscillator_system({10.0, 0.1}), test::ramp_load(1, 0),
                                   {1.0, 1e-3, 2.5e-3}, {}),
               InputError);
}

TEST(DecoupledInput, RejectsTooLargeDefectiveBlock) {
  DecoupledOptions options;
  options.max_exact_block_size = 1;
  EXPECT_THROW(
      integrate_decoupled(test::oscillator_system({10.0, 1.0}), test::ramp_load(1, 0), sdof_grid, options),
      NumericalError);
}

}  // namespace
}  // namespace railmodal::solver
