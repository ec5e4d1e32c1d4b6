// The coupled wheelset/two-rail model (docs/formulation.md §6.7) on small modal bodies: a wheelset of a
// rigid spin and four suspended/flexible modes, a rail of three modes, both with a static correction, on the
// S1002/UIC60 quasi-static state. Checked against what it was not derived from: (1) at rest on smooth rails
// every scheme stays at the quasi-static state; (2) under a small harmonic roughness on both rails, without
// friction, the steady force amplitudes are those of the linearised coupling solved in the frequency
// domain from the bodies' own receptances, (I + k N(Ω)) F̂ = k r̂ (eq. 6.137), which uses none of the
// time-domain code.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "../allocation_counter.hpp"
#include "common/error.hpp"
#include "contact/kalker_linear.hpp"
#include "contact/wheel_rail_contact.hpp"
#include "mesher/profile.hpp"
#include "mesher/wheel_profile.hpp"
#include "modal/solid_element.hpp"
#include "solver/coupled_integrators.hpp"
#include "solver/wheelset_track.hpp"
#include "synthetic_bodies.hpp"

namespace railmodal::solver {
namespace {

using contact::Side;
using Eigen::Vector3d;
using namespace synthetic;

// Receptance Φ_c (K − ω² + iωC)⁻¹ Φ_cᵀ + R of a body of modal_model's form (K, C diagonal).
Eigen::MatrixXcd receptance(const ModalBodyData& body, double omega) {
  const modal::ReducedModel& m = body.model;
  Eigen::VectorXcd inverse(m.mode_count());
  for (Eigen::Index r = 0; r < m.mode_count(); ++r) {
    const double w = m.rigid(r) ? 0.0 : m.omega(r);
    inverse(r) = 1.0 / std::complex<double>(w * w - omega * omega, 2.0 * m.zeta(r) * w * omega);
  }
  return m.contact_rows * inverse.asDiagonal() * m.contact_rows.transpose() + body.correction->contact;
}

struct CoupledRun {
  CoupledResult result;
  Eigen::Vector3d mean_left, mean_right;
};

CoupledRun run(const std::string& scheme, double left_amplitude, double right_amplitude, double frequency,
               double duration, double step, double friction) {
  const ModalBodyData w = wheelset(), r = rail();
  const WheelsetTrackModel model(w, r, centred_state(), kSpeed);
  const WheelsetTrackSettings settings{.speed = kSpeed, .friction_coefficient = friction};
  const auto profile = [=](double amplitude) {
    return [=](double x) { return amplitude * std::sin(2.0 * kPi * frequency * x / kSpeed); };
  };
  WheelRailContacts contacts(model, centred_state(), settings, profile(left_amplitude),
                             profile(right_amplitude), step);
  const TimeGrid grid{.t_end = duration, .step = step, .output_interval = step};
  CoupledRun out{scheme == "newmark"
                     ? integrate_coupled_newmark(model.bodies(), contacts, grid)
                     : integrate_coupled_decoupled(model.bodies(), contacts, grid, DecoupledOptions{}),
                 contacts.quasi_static_force(Side::left), contacts.quasi_static_force(Side::right)};
  return out;
}

// (1) Smooth rails, at rest: the quasi-static state is an equilibrium of the model, so nothing moves (the
// contact solve returns F̄ to its tolerance, 1e-10 of N̄, and the bodies see zero load).
TEST(WheelsetTrack, AtRestOnSmoothRailsStaysAtTheQuasiStaticState) {
  for (const std::string scheme : {"decoupled", "newmark"}) {
    SCOPED_TRACE(scheme);
    const CoupledRun r = run(scheme, 0.0, 0.0, 100.0, 2e-3, 5e-6, 0.4);
    EXPECT_LE(r.result.forces.cwiseAbs().maxCoeff(), 1e-8 * centred_state().left.normal_force);
    EXPECT_LE(r.result.outputs.cwiseAbs().maxCoeff(), 1e-15);
    // F̄ carries the normal force N̄ and the spin's creep force (φ̄ ≠ 0 on the 1.39° contact angle).
    const Vector3d left = contact_frame_forces(centred_state().left, r.mean_left);
    EXPECT_NEAR(left(0), centred_state().left.normal_force, 1e-9 * left(0));
    EXPECT_GT(std::abs(left(2)), 1.0);
  }
}

// (2) A 1 nm roughness at 500 Hz under the left wheel, half of it under the right (so the wheelset rolls as
// well as bounces and a left/right mix-up shows), no friction: the normal forces' steady amplitudes against
// the frequency-domain solution of the linearised coupling (k = (3/2) N̄/δ̄ along each normal).
TEST(WheelsetTrack, SmallRoughnessGivesTheLinearisedFrequencyResponse) {
  const double amplitude = 1e-9, frequency = 500.0, step = 2e-6, duration = 0.03;
  const contact::WheelsetQuasiStaticState& state = centred_state();
  const double omega = 2.0 * kPi * frequency;
  // The linearised problem: F₃ − N̄ = k (r − n·Δu), Δu_s = H_w[s, ·] (n F₃) + H_r,s n_s F₃,s.
  const Eigen::MatrixXcd hw = receptance(wheelset(), omega), hr = receptance(rail(), omega);
  const std::array<const contact::QuasiStaticContact*, 2> q{&state.left, &state.right};
  const std::array<Eigen::Index, 2> wheel{3, 0};  // the left wheel's rows follow the right's
  Eigen::Matrix2cd n_matrix;
  for (int s = 0; s < 2; ++s)
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector3cd ns = q[s]->frame.normal.cast<std::complex<double>>();
      const Eigen::Vector3cd nj = q[j]->frame.normal.cast<std::complex<double>>();
      std::complex<double> value = ns.dot(hw.block(wheel[s], wheel[j], 3, 3) * nj);
      if (s == j) {
        const Eigen::Matrix3cd t = q[s]->rail_axes.cast<std::complex<double>>();
        value += ns.dot(t * hr * t.transpose() * ns);
      }
      n_matrix(s, j) = value;
    }
  const double k = 1.5 * state.left.normal_force / state.left.patch.approach;
  const Eigen::Vector2cd expected = (Eigen::Matrix2cd::Identity() + k * n_matrix)
                                        .lu()
                                        .solve(Eigen::Vector2cd(k * amplitude, 0.5 * k * amplitude));

  for (const std::string scheme : {"decoupled", "newmark"}) {
    SCOPED_TRACE(scheme);
    const CoupledRun r = run(scheme, amplitude, 0.5 * amplitude, frequency, duration, step, 0.0);
    const Eigen::Index samples = r.result.time.size(), window = samples / 3;  // transients ~ e^{−ζωt}: gone
    const WheelsetTrackModel model(wheelset(), rail(), state, kSpeed);
    for (int s = 0; s < 2; ++s) {
      const auto rows = model.rows(s == 0 ? Side::left : Side::right);
      // Least-squares fit a sin Ωt + b cos Ωt + c of the normal force's deviation over the last third.
      Eigen::MatrixXd basis(window, 3);
      Eigen::VectorXd force(window);
      for (Eigen::Index i = 0; i < window; ++i) {
        const Eigen::Index j = samples - window + i;
        const double t = r.result.time(j);
        basis.row(i) << std::sin(omega * t), std::cos(omega * t), 1.0;
        const Vector3d rail_force =
            (s == 0 ? r.mean_left : r.mean_right) + r.result.forces.col(j).segment<3>(rows.rail_load);
        force(i) = contact_frame_forces(*q[s], rail_force)(0) - q[s]->normal_force;
      }
      const Eigen::Vector3d fit = basis.colPivHouseholderQr().solve(force);
      const std::complex<double> measured(fit(0), fit(1));
      // Tolerance: the scheme's O((Ωh)²) = 4e-5 (FOH: /12, Newmark's period error /12 on the phase), the
      // Hertz law's curvature at r̂/δ̄ ~ 2e-5, the decayed transient e^{−ζωt} < 1e-5.
      const double error = std::abs(measured - expected(s)) / std::abs(expected(s));
      std::printf("%s, side %d: |F3^| = %.6e N (linearised %.6e), relative difference %.2e\n", scheme.c_str(),
                  s, std::abs(measured), std::abs(expected(s)), error);
      EXPECT_LT(error, 2e-4) << "side " << s << ": " << measured << " against " << expected(s);
    }
  }
}

// (3) The convective part of the material velocity (eqs. 6.160–6.164). By hand: a rail field with the
// slope ∂w_y/∂x = s under the left contact is, for the material that flows at −V e_x through the rail's
// mesh, a lateral velocity ẇ_y − V s = −V s; the wheel at rest then slips at Δv = +V s e_y relative to it,
// Δξ₂ = t₂·Δv / V = s cos δ, Δξ₁ = 0, and Kalker's linear theory gives the lateral force on the wheel
// ΔF₂ = −G a b C22 s cos δ (6.40), no ΔF₁, no ΔF₃. The same slope under the wheel as well (both materials
// turning alike) gives no creep. Then, with the static corrections' feedthrough D, the solve's forces are a
// fixed point of the law at the kinematics written from the bodies' data: Δu = −(R_w + T R_r Tᵀ)(F − F̄),
// Δv = V s e_y + V T (D_c X̂)_r Tᵀ (F − F̄).
TEST(WheelsetTrack, ConvectiveVelocityGivesTheHandComputedCreepage) {
  const ModalBodyData w = convective_wheelset(), r = convective_rail();
  const contact::WheelsetQuasiStaticState& state = centred_state();
  const WheelsetTrackModel model(w, r, state, kSpeed, ConvectiveVelocity::modal_and_residual);
  const WheelsetTrackSettings settings{
      .speed = kSpeed, .friction_coefficient = 0.4, .creep = CreepModel::linear};
  const auto smooth = [](double) { return 0.0; };
  WheelRailContacts contacts(model, state, settings, smooth, smooth, 1e-5);
  const CoupledBodies& bodies = model.bodies();
  const auto rows = model.rows(Side::left);
  ASSERT_GE(rows.wheel_convection, 0);
  const double slope = 1e-4;  // rad, a small angle: the linear theory's range
  const contact::QuasiStaticContact& q = state.left;
  const Eigen::Vector3d mean = contacts.quasi_static_force(Side::left);
  // (F₃, F₁, F₂) on the wheel less the quasi-static ones.
  const auto wheel_force_change = [&](const Eigen::VectorXd& forces) -> Eigen::Vector3d {
    return contact_frame_forces(q, mean + forces.segment<3>(rows.rail_load)) - contact_frame_forces(q, mean);
  };
  const Eigen::MatrixXd no_feedthrough = Eigen::MatrixXd::Zero(bodies.output_size(), bodies.load_size());
  Eigen::VectorXd free = Eigen::VectorXd::Zero(bodies.output_size());
  Eigen::VectorXd forces = Eigen::VectorXd::Zero(bodies.load_size());
  free(rows.rail_convection + 1) = slope;
  contacts.solve(0.0, free, no_feedthrough, forces);
  const contact::CreepCoefficients c = contact::kalker_creep_coefficients(
      q.patch.rolling_semi_axis / q.patch.transverse_semi_axis, q.poisson_ratio);
  const double expected = -q.shear_modulus * q.patch.rolling_semi_axis * q.patch.transverse_semi_axis *
                          c.c22 * slope * std::cos(q.contact_angle);
  const Eigen::Vector3d change = wheel_force_change(forces);
  std::printf("[measured] slope %.0e under the left rail: ΔF2 = %.6e N (hand %.6e), ΔF1 %.1e, ΔF3 %.1e N\n",
              slope, change(2), expected, change(1), change(0));
  // The linear theory is linear: the solve's tolerance 1e-10 of 2 N̄ is the only difference.
  EXPECT_NEAR(change(2), expected, 1e-9 * std::abs(expected) + 2e-10 * q.normal_force);
  EXPECT_LT(std::abs(change(1)) + std::abs(change(0)), 2e-10 * q.normal_force);
  EXPECT_GT(std::abs(expected), 1e3);  // a force the test resolves: G a b C22 s ~ kN

  free(rows.wheel_convection + 1) = slope;  // the wheel's material turns alike
  forces.setZero();
  contacts.solve(0.0, free, no_feedthrough, forces);
  EXPECT_LT(forces.cwiseAbs().maxCoeff(), 2e-10 * q.normal_force);

  free(rows.wheel_convection + 1) = 0.0;
  const Eigen::MatrixXd feedthrough = bodies.static_feedthrough();
  const long allocations_before = allocations::count.load();
  contacts.solve(0.0, free, feedthrough, forces);
  EXPECT_EQ(allocations::count.load(), allocations_before);  // the kinematics are fixed-size (6 × 6)
  const contact::WheelRailContactLaw law(q, 0.4, kSpeed, std::make_unique<contact::KalkerLinearTheory>());
  const Eigen::Vector3d f_left = forces.segment<3>(rows.rail_load);
  const Eigen::Matrix3d t = q.rail_axes;
  const Eigen::Matrix3d wheel_flexibility = w.correction->contact.block<3, 3>(3, 3);
  const Eigen::Vector3d du = -(wheel_flexibility + t * r.correction->contact * t.transpose()) * f_left;
  const Eigen::Vector3d dv = kSpeed * (slope * Eigen::Vector3d::UnitY() +
                                       t * r.correction->contact_convection * t.transpose() * f_left);
  const Eigen::Vector3d law_force = law.evaluate(du, dv, 0.0).rail_force - mean;
  std::printf(
      "[measured] with the corrections' feedthrough: ΔF_rail (%.6e, %.6e, %.6e) N, the law's (%.6e, %.6e, "
      "%.6e)\n",
      f_left(0), f_left(1), f_left(2), law_force(0), law_force(1), law_force(2));
  // Newton's tolerance, 1e-10 of 2 N̄.
  EXPECT_LT((f_left - law_force).cwiseAbs().maxCoeff(), 1e-9 * q.normal_force);
  // The residual's convective rows are in it: the same law without them is far from the solve's forces.
  const Eigen::Vector3d without =
      law.evaluate(du, kSpeed * slope * Eigen::Vector3d::UnitY(), 0.0).rail_force - mean;
  EXPECT_GT((f_left - without).cwiseAbs().maxCoeff(), 1e-6 * q.normal_force);
  // Bodies without the rows cannot give the convective velocity.
  EXPECT_THROW(WheelsetTrackModel(wheelset(), r, state, kSpeed, ConvectiveVelocity::modal), InputError);
  ModalBodyData uncorrected_rows = r;
  uncorrected_rows.correction->contact_convection.resize(0, 0);
  EXPECT_THROW(WheelsetTrackModel(w, uncorrected_rows, state, kSpeed, ConvectiveVelocity::modal_and_residual),
               InputError);
  // The modes' part alone needs no residual rows, and leaves the correction's out of the kinematics: the
  // same solve is then a fixed point of the law without them.
  const WheelsetTrackModel modal_only(w, uncorrected_rows, state, kSpeed, ConvectiveVelocity::modal);
  WheelRailContacts modal_contacts(modal_only, state, settings, smooth, smooth, 1e-5);
  Eigen::VectorXd modal_forces = Eigen::VectorXd::Zero(bodies.load_size());
  modal_contacts.solve(0.0, free, modal_only.bodies().static_feedthrough(), modal_forces);
  const Eigen::Vector3d f_modal = modal_forces.segment<3>(rows.rail_load);
  const Eigen::Vector3d du_modal = -(wheel_flexibility + t * r.correction->contact * t.transpose()) * f_modal;
  const Eigen::Vector3d law_modal =
      law.evaluate(du_modal, kSpeed * slope * Eigen::Vector3d::UnitY(), 0.0).rail_force - mean;
  EXPECT_LT((f_modal - law_modal).cwiseAbs().maxCoeff(), 1e-9 * q.normal_force);  // Newton's, as above
}

}  // namespace
}  // namespace railmodal::solver
