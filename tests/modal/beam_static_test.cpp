// Steady state of the moving-frame beam (docs/formulation.md §2, eq. R at
// q̇ = 0) against Frýba's closed form, and the static modal correction
// (§5, eqs. 5.1, 5.2) of the 1D demonstrator: 42 m, 100 elements, 300 km/h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include "common/error.hpp"
#include "mesher/beam_mesh.hpp"
#include "modal/eigensolver.hpp"
#include "modal/moving_load_closed_form.hpp"
#include "modal/reduced_model.hpp"
#include "modal/static_correction.hpp"

namespace railmodal::modal {
namespace {

constexpr double kLength = 42.0;
constexpr int kElements = 100;
constexpr double kSpeed = 300.0 / 3.6;  // DATA.md §1
constexpr double kForce = -56.1e3;      // downward, at the contact node

struct Demonstrator {
  mesher::BeamMesh mesh;
  FeModel fe;
  EigenPairs modes;      // all of them
  ReducedModel reduced;  // all of them
};

const Demonstrator& demonstrator() {
  static const Demonstrator d = [] {
    Demonstrator made;
    made.mesh = mesher::uniform_cyclic_mesh(kLength, kElements);
    made.fe = assemble_beam(made.mesh, BeamProperties{});
    ModeSelection all;
    all.count = made.fe.dof_count();
    made.modes = DenseEigensolver{}.lowest_modes(made.fe.K + made.fe.Kw, made.fe.M, all);
    made.reduced = project(made.fe, made.modes, Eigen::VectorXd::Zero(made.fe.dof_count()));
    return made;
  }();
  return d;
}

Eigen::VectorXd steady_state(const FeModel& fe, double speed) {
  return kForce *
         static_displacements(fe, speed, unit_columns(fe.dof_count(), fe.contact_dofs)).displacements;
}

// Both sides solve EI w'''' + ρAV² w'' − cV w' + k w = F δ: the FE one with
// Hermite elements of h = 0.42 m (βh = 0.48) on a 42 m cycle (periodic
// images at e^{−βL} ~ 1e-21), the closed form exactly on an infinite beam.
TEST(BeamSteadyState, MatchesFrybaClosedFormAt300kmh) {
  const Demonstrator& d = demonstrator();
  const Eigen::VectorXd q = steady_state(d.fe, kSpeed);
  const MovingLoadSteadyState closed_form(BeamProperties{}, kSpeed);
  const double w_closed = kForce * closed_form.compliance(0.0);
  const double w_fe = q(d.fe.contact_dofs(0));
  const double contact_error = std::abs(w_fe - w_closed) / std::abs(w_closed);
  double profile_error = 0.0, asymmetry_fe = 0.0, asymmetry_closed = 0.0;
  const int c = d.mesh.contact_node;
  for (int offset = 1; offset <= 24; ++offset) {  // ±10 m around the load
    const double xi = d.mesh.x(c + offset);
    profile_error =
        std::max({profile_error, std::abs(q(2 * (c + offset)) - kForce * closed_form.compliance(xi)),
                  std::abs(q(2 * (c - offset)) - kForce * closed_form.compliance(-xi))});
    asymmetry_fe = std::max(asymmetry_fe, std::abs(q(2 * (c - offset)) - q(2 * (c + offset))));
    asymmetry_closed = std::max(
        asymmetry_closed, std::abs(kForce * (closed_form.compliance(-xi) - closed_form.compliance(xi))));
  }
  profile_error /= std::abs(w_closed);
  std::printf(
      "[measured] steady state at %.2f m/s: w_FE(0) = %.6e m, closed form %.6e m, relative error %.3e\n",
      kSpeed, w_fe, w_closed, contact_error);
  std::printf(
      "[measured] profile |xi| <= 10 m: max error %.3e of w(0); asymmetry FE %.4e m, closed form %.4e m\n",
      profile_error, asymmetry_fe, asymmetry_closed);
  EXPECT_LT(contact_error, 0.01);
  EXPECT_LT(profile_error, 0.01);
  // The damping-induced asymmetry (a few % of w(0)) has the closed form's sign and size.
  EXPECT_NEAR(asymmetry_fe, asymmetry_closed, 0.05 * asymmetry_closed);
  EXPECT_GT(std::abs(q(2 * (c - 1))), std::abs(q(2 * (c + 1))));  // bowl behind the load
}

TEST(StaticCorrection, VanishesWithAllModesKept) {
  const Demonstrator& d = demonstrator();
  const StaticCorrection r = static_correction(d.fe, d.reduced, kSpeed);
  const double relative = r.contact.norm() / r.full_contact.norm();
  std::printf("[measured] all %ld modes: |R_cc| / |K_eq^-1|_cc = %.2e\n", static_cast<long>(r.modes),
              relative);
  // Φ K̃⁻¹ Φᵀ = K_eq⁻¹ exactly when Φ is square; the residual is the round-off
  // of diag(ω²) = Φᵀ(K + Kw)Φ (backward error ~1e-14) amplified by cond(K̃) ~ 1e6.
  EXPECT_LT(relative, 1e-7);
}

// At V = 0 the pencil is symmetric and R_cc is the spectral tail
// Σ_{r>m} φ_r(c)² / ω_r² (positive): an independent formula for eq. 5.1.
TEST(StaticCorrection, IsTheSpectralTailAtRest) {
  const Demonstrator& d = demonstrator();
  const Eigen::Index m = 50;
  const StaticCorrection r = static_correction(d.fe, d.reduced.leading(m), 0.0);
  const Eigen::RowVectorXd phi_c = d.reduced.contact_rows;
  double tail = 0.0;
  for (Eigen::Index j = m; j < phi_c.size(); ++j) tail += phi_c(j) * phi_c(j) / std::pow(d.modes.omega(j), 2);
  EXPECT_GT(tail, 0.0);
  EXPECT_NEAR(r.contact(0, 0), tail, 1e-9 * tail);
}

TEST(StaticCorrection, FiftyModesPlusCorrectionReproducePhysicalStatics) {
  const Demonstrator& d = demonstrator();
  const ReducedModel fifty = d.reduced.leading(50);
  const StaticCorrection r = static_correction(d.fe, fifty, kSpeed);
  // Physical reference by a dense LU of K_eq, independent of the UMFPACK path.
  const Eigen::MatrixXd k_eq(equivalent_stiffness(d.fe, kSpeed));
  const Eigen::VectorXd physical =
      k_eq.fullPivLu().solve(unit_columns(d.fe.dof_count(), d.fe.contact_dofs).col(0));
  const double w_physical = physical(d.fe.contact_dofs(0));
  // The modal part straight from the reduced model's equation (eq. 2.8 at η̈ = η̇ = 0).
  const Eigen::VectorXd eta =
      modal_stiffness(fifty, kSpeed).lu().solve(fifty.contact_rows.row(0).transpose());
  const double w_modal = fifty.contact_rows.row(0).dot(eta);
  const double corrected_error = std::abs(w_modal + r.contact(0, 0) - w_physical) / std::abs(w_physical);
  const double modal_offset = (w_modal - w_physical) / w_physical;
  std::printf("[measured] 50 modes at %.2f m/s: modal alone %.6e m/N, physical %.6e m/N, offset %.3f %%\n",
              kSpeed, w_modal, w_physical, 100 * modal_offset);
  std::printf(
      "[measured] modal + R vs physical: relative error %.2e; stored identity error %.2e, UMFPACK residual "
      "%.2e\n",
      corrected_error, r.identity_error, r.static_solve_residual);
  // Two LU solves of K_eq (cond ~1e8 from the rotations) and one of K̃: ~1e-12.
  EXPECT_LT(corrected_error, 1e-10);
  EXPECT_LT(r.identity_error, 1e-12);
  // 50 modes reach ~2.6 kHz; the missing static flexibility is a visible offset.
  EXPECT_GT(std::abs(modal_offset), 1e-3);
  EXPECT_LT(modal_offset, 0.0);  // the modes alone are too stiff
}

// ---------------------------------------------------------------- the residual's series in s (eq. 5.7)

// R(s) = (Z(s)⁻¹B)_c − Φ_c Z̃(s)⁻¹ Φ_cᵀ with Z(s) = K_eq + s C_eq + s² M, by dense complex LUs: what the
// series R₀ + s R₁ + s² R₂ approximates, computed without it.
Eigen::MatrixXcd exact_residual(const FeModel& fe, const ReducedModel& model, double speed,
                                std::complex<double> s) {
  const Eigen::MatrixXcd z =
      (Eigen::MatrixXd(equivalent_stiffness(fe, speed)).cast<std::complex<double>>() +
       s * Eigen::MatrixXd(equivalent_damping(fe, speed)) + s * s * Eigen::MatrixXd(fe.M))
          .eval();
  const Eigen::MatrixXcd physical =
      z.partialPivLu().solve(unit_columns(fe.dof_count(), fe.contact_dofs).cast<std::complex<double>>());
  Eigen::MatrixXcd z_modal =
      modal_stiffness(model, speed).cast<std::complex<double>>() + s * modal_equivalent_damping(model, speed);
  z_modal.diagonal().array() += s * s;
  const Eigen::MatrixXcd phi_c = model.contact_rows.cast<std::complex<double>>();
  return physical(fe.contact_dofs, Eigen::all) - phi_c * z_modal.partialPivLu().solve(phi_c.transpose());
}

Eigen::MatrixXcd series(const StaticCorrection& r, std::complex<double> s) {
  return r.contact.cast<std::complex<double>>() + s * r.first_order + s * s * r.second_order;
}

// At V = 0 without damping R(s) = Σ_{r>m} φ_r φ_rᵀ / (ω_r² + s²): R₁ = 0 and R₂ = −Σ_{r>m} φ_r(c)² / ω_r⁴.
TEST(StaticCorrectionSeries, IsTheSpectralTailAtRest) {
  const Demonstrator& d = demonstrator();
  FeModel undamped = d.fe;
  undamped.Cw.setZero();
  const ReducedModel all = project(undamped, d.modes, Eigen::VectorXd::Zero(undamped.dof_count()));
  const Eigen::Index m = 50;
  const Eigen::MatrixXd shapes = d.modes.shapes.leftCols(m);
  const StaticCorrection r = static_correction(undamped, all.leading(m), 0.0, &shapes);
  const Eigen::RowVectorXd phi_c = all.contact_rows;
  double tail = 0.0;
  for (Eigen::Index j = m; j < phi_c.size(); ++j) tail += phi_c(j) * phi_c(j) / std::pow(d.modes.omega(j), 4);
  std::printf("[measured] R2 = %.6e m s^2/N, spectral tail %.6e; |R1| = %.1e\n", r.second_order(0, 0), -tail,
              std::abs(r.first_order(0, 0)));
  // The tail's terms fall as ω_r⁻⁴ from the 51st mode: round-off of three solves against it, ~1e-9.
  EXPECT_NEAR(r.second_order(0, 0), -tail, 1e-8 * tail);
  EXPECT_LT(std::abs(r.first_order(0, 0)), 1e-8 * tail * d.modes.omega(m));
}

// With damping and at speed (non-symmetric K_eq, gyroscopic C_eq) the discarded modes also couple to the kept
// ones through C_eq and K_eq's skew part, which the series (the discarded modes' own dynamics) leaves out:
// it is not R(s)'s Taylor expansion, but it must still take most of R(s)'s frequency dependence that R₀
// alone misses (O(s) from the bed's damping, O(s²) from the inertia).
TEST(StaticCorrectionSeries, TakesMostOfTheResidualsFrequencyDependenceAtSpeed) {
  const Demonstrator& d = demonstrator();
  const Eigen::Index m = 50;
  const ReducedModel fifty = d.reduced.leading(m);
  const Eigen::MatrixXd shapes = d.modes.shapes.leftCols(m);
  const StaticCorrection r = static_correction(d.fe, fifty, kSpeed, &shapes);
  // The left residual fields (K_eq is not symmetric at speed: V Kcw) meet Ĝ K_eq Ĝ = Ĝ to round-off of
  // solves with cond ~1e8 (measured 8.7e-13); the right fields in their place miss it by 8.5e-7 (measured).
  std::printf("[measured] series identity error %.2e\n", r.series_identity_error);
  EXPECT_LT(r.series_identity_error, 1e-8);
  const double first_truncated = d.modes.omega(m);
  for (const double fraction : {0.5, 0.25, 0.125}) {
    const std::complex<double> s(0.0, fraction * first_truncated);
    const Eigen::MatrixXcd exact = exact_residual(d.fe, fifty, kSpeed, s);
    const double error = (series(r, s) - exact).norm() / exact.norm();
    const double quasi_static = (r.contact.cast<std::complex<double>>() - exact).norm() / exact.norm();
    std::printf("[measured] ω = %.4f ω_{m+1}: series error %.3e, R0 alone %.3e\n", fraction, error,
                quasi_static);
    // Measured: a sixth of R₀'s error at ω_{m+1}/2, a twentieth and a sixtieth below. A fifth is demanded:
    // at ω_{m+1}/2 the tail's next term, (ω/ω_{m+1})² of the last kept one, is still a quarter of it.
    EXPECT_LT(error, 0.2 * quasi_static);
  }
}

// β K_eq added to the physical damping and β K̃ to the modes' give what eq. 5.9 makes of the series.
TEST(StaticCorrectionSeries, StiffnessDampingFollowsFromTheSeries) {
  const Demonstrator& d = demonstrator();
  const double beta = 1e-4;  // s; ω β ~ 1 near 1.6 kHz, so every term of eq. 5.9 counts
  const ReducedModel fifty = d.reduced.leading(50);
  const Eigen::MatrixXd shapes = d.modes.shapes.leftCols(50);
  FeModel damped_fe = d.fe;
  damped_fe.Cw += beta * equivalent_stiffness(d.fe, kSpeed);
  ReducedModel damped_modes = fifty;
  damped_modes.Cw += beta * modal_stiffness(fifty, kSpeed);
  const StaticCorrection direct = static_correction(damped_fe, damped_modes, kSpeed, &shapes);
  const StaticCorrection derived =
      with_stiffness_damping(static_correction(d.fe, fifty, kSpeed, &shapes), beta);
  // Round-off of the solves with K_eq (cond ~1e8).
  EXPECT_LT(std::abs(derived.first_order(0, 0) - direct.first_order(0, 0)),
            1e-8 * std::abs(direct.first_order(0, 0)));
  EXPECT_LT(std::abs(derived.second_order(0, 0) - direct.second_order(0, 0)),
            1e-8 * std::abs(direct.second_order(0, 0)));
  EXPECT_THROW(with_stiffness_damping(direct, std::nan("")), InputError);
  EXPECT_THROW(with_stiffness_damping(direct, -1.0), InputError);
  EXPECT_THROW(with_stiffness_damping(static_correction(d.fe, fifty, kSpeed), beta),
               InputError);  // no series
}

// Truncation (eq. 5.3) needs no shapes, the series does (eq. 5.8): cut to another m it is dropped, at its own
// m it is kept.
TEST(StaticCorrectionSeries, TruncationKeepsTheSeriesOnlyAtItsOwnModeCount) {
  const Demonstrator& d = demonstrator();
  const Eigen::MatrixXd shapes = d.modes.shapes.leftCols(50);
  const StaticCorrection fifty = static_correction(d.fe, d.reduced.leading(50), kSpeed, &shapes);
  ASSERT_TRUE(fifty.has_series());
  EXPECT_FALSE(truncated_correction(fifty, d.reduced.leading(30), kSpeed).has_series());
  const StaticCorrection same = truncated_correction(fifty, d.reduced.leading(50), kSpeed);
  ASSERT_TRUE(same.has_series());
  EXPECT_EQ(same.second_order, fifty.second_order);
  EXPECT_THROW(static_correction(d.fe, d.reduced.leading(30), kSpeed, &shapes), InputError);  // 50 shapes
}

// The convective rows of the static field (eqs. 5.10–5.11): the physical slope under the moving load
// D_c K_eq⁻¹B against Frýba's closed form (its w' at ξ = 0 by a central difference), and modes plus the
// residual's rows against a dense LU of K_eq; truncation (5.11) against a correction made at the other m.
TEST(StaticCorrectionConvection, SlopeUnderTheLoadMatchesFrybaAndModesPlusResidualTheDenseSolve) {
  const Demonstrator& d = demonstrator();
  ASSERT_EQ(d.reduced.contact_convection.rows(), 1);
  const StaticCorrection r = static_correction(d.fe, d.reduced.leading(50), kSpeed);
  ASSERT_TRUE(r.has_convection());
  const MovingLoadSteadyState closed_form(BeamProperties{}, kSpeed);
  const double h = 1e-4;  // m: the central difference's error ~ h² w'''/6, 1e-8 of the slope
  const double slope_closed = (closed_form.compliance(h) - closed_form.compliance(-h)) / (2 * h);
  const double slope_fe = r.full_contact_convection(0, 0);
  // The damped beam's slope under the load is the bowl's asymmetry, 1 % of |w(0)| |κ|. The Hermite
  // elements' (βh = 0.48) error in w(0) is 2.2e-4 (the test above); the slope's is measured 2.0e-4.
  const double scale = std::abs(closed_form.compliance(0.0) * closed_form.wavenumbers()[0]);
  std::printf("[measured] slope under the load: FE %.6e 1/N, closed form %.6e 1/N (|w(0)| |κ| %.3e)\n",
              slope_fe, slope_closed, scale);
  EXPECT_NEAR(slope_fe, slope_closed, 1e-3 * std::abs(slope_closed));
  // Modes plus the residual's rows (eq. 5.10) reproduce the dense solve's θ at the contact node.
  const Eigen::MatrixXd k_eq(equivalent_stiffness(d.fe, kSpeed));
  const Eigen::VectorXd physical =
      k_eq.fullPivLu().solve(unit_columns(d.fe.dof_count(), d.fe.contact_dofs).col(0));
  const ReducedModel fifty = d.reduced.leading(50);
  const Eigen::MatrixXd eta = modal_stiffness(fifty, kSpeed).lu().solve(fifty.contact_rows.transpose());
  const double slope_dense = physical(d.fe.contact_dofs(0) + 1);
  const double modal = (fifty.contact_convection * eta)(0, 0);
  std::printf("[measured] slope: 50 modes %.6e, residual rows %.6e, dense %.6e 1/N\n", modal,
              r.contact_convection(0, 0), slope_dense);
  // The residual's rows are 1 % of the slope; the dense and the sparse LU agree to ~cond(K_eq) ε.
  EXPECT_NEAR(modal + r.contact_convection(0, 0), slope_dense, 1e-9 * std::abs(slope_dense));
  EXPECT_GT(std::abs(r.contact_convection(0, 0)), 1e-3 * std::abs(slope_dense));
  const StaticCorrection thirty = static_correction(d.fe, d.reduced.leading(30), kSpeed);
  const StaticCorrection truncated = truncated_correction(r, d.reduced.leading(30), kSpeed);
  EXPECT_NEAR(truncated.contact_convection(0, 0), thirty.contact_convection(0, 0),
              1e-10 * std::abs(slope_dense));
  // Without the modes' rows (a modes artifact before version 5) the correction has none either.
  ReducedModel without = fifty;
  without.contact_convection.resize(0, 0);
  EXPECT_FALSE(static_correction(d.fe, without, kSpeed).has_convection());
}

TEST(StaticCorrection, RejectsModesOfAnotherModel) {
  const Demonstrator& d = demonstrator();
  ReducedModel other = d.reduced.leading(10);
  other.contact_dofs(0) += 2;
  EXPECT_THROW(static_correction(d.fe, other, kSpeed), InputError);
}

}  // namespace
}  // namespace railmodal::modal
