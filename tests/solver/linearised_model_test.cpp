// The linearised wheelset/track model (docs/formulation.md §6.8) on the small modal bodies of
// synthetic_bodies.hpp and the S1002/UIC60 quasi-static state, checked against the assembled coupled system
// (6.144), which uses neither the pole expansions nor the low-rank formulas: its direct frequency-domain
// solve (receptances), its dense eigen-decomposition (eigenvalues, eigenvectors) and its exact decoupled
// integration under the same roughness (the analytic response).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "common/error.hpp"
#include "solver/coupled_integrators.hpp"
#include "solver/integrators.hpp"
#include "solver/linearised_wheelset_track.hpp"
#include "synthetic_bodies.hpp"

namespace railmodal::solver {
namespace {

using namespace synthetic;
using Eigen::MatrixXcd;
using Eigen::VectorXcd;

struct Linearised {
  ModalBodyData w, r;
  std::unique_ptr<WheelsetTrackModel> track;
  std::unique_ptr<LinearisedModel> model;
  AssembledLinearSystem assembled;

  Linearised(double friction, double attack_angle, bool damped,
             std::vector<contact::Side> sides = {contact::Side::left, contact::Side::right})
      : w(wheelset()), r(rail()) {
    if (!damped) w.model.zeta.setZero(), r.model.zeta.setZero();
    track = std::make_unique<WheelsetTrackModel>(w, r, centred_state(), kSpeed);
    model = std::make_unique<LinearisedModel>(
        track->bodies(), wheelset_track_contacts(*track, centred_state(), {friction, attack_angle}, sides));
    assembled = model->assembled();
  }

  // [[0, I], [−M⁻¹K, −M⁻¹C]] for x = [q; v], or its balanced similar [[0, ρI], [−M⁻¹K/ρ, −M⁻¹C]] for
  // x̃ = [ρ q; v] (the same eigenvalues; with ‖K‖ ~ ρ² its blocks are all of size ρ, so a dense solver's
  // backward error ε‖Ã‖ is ε ρ instead of ε ‖K‖).
  MatrixXd state_matrix(double balance = 1.0) const {
    const Eigen::Index n = assembled.mass.rows();
    MatrixXd a = MatrixXd::Zero(2 * n, 2 * n);
    a.topRightCorner(n, n) = balance * MatrixXd::Identity(n, n);
    a.bottomLeftCorner(n, n) = -assembled.mass.inverse() * assembled.stiffness / balance;
    a.bottomRightCorner(n, n) = -assembled.mass.inverse() * assembled.damping;
    return a;
  }
};

double relative(const MatrixXcd& a, const MatrixXcd& b) {
  return (a - b).norm() / b.norm();
}

// The assembled system (6.144) as one dense body driven by the two contacts' roughness r, its outputs the
// contacts' approaches s = n·(y_wheel − y_rail) − r (6.143), from the assembled outputs.
DenseSecondOrderSystem approach_system(const Linearised& l) {
  const AssembledLinearSystem& a = l.assembled;
  MatrixXd q = MatrixXd::Zero(2, a.output_rows.rows());
  for (Eigen::Index c = 0; c < 2; ++c) {
    const LinearContactPoint& p = l.model->contacts()[c];
    q.block<1, 3>(c, l.model->output_offset(p.wheel_body) + p.wheel_output) = p.law.normal.transpose();
    q.block<1, 3>(c, l.model->output_offset(p.rail_body) + p.rail_output) -= p.law.normal.transpose();
  }
  return DenseSecondOrderSystem(a.mass, a.damping, a.stiffness, a.roughness_load, q * a.output_rows,
                                q * a.roughness_feedthrough - MatrixXd::Identity(2, 2));
}

TEST(LinearisedModel, ReceptancesEqualTheAssembledSystemsDirectSolve) {
  for (const double mu : {0.0, 0.4}) {
    const Linearised l(mu, 5e-3, true);
    for (const double f : {30.0, 450.0, 1000.0, 2900.0}) {
      const Complex s(0.0, 2.0 * kPi * f);
      // The uncoupled bodies' pole sums against a direct solve of each body's own matrices: the assembled
      // system with the contacts' stiffness k = 0 is not at hand, so compare the body blocks of the assembled
      // system without coupling rows: H_b = Y_b (s² + sC_b + K_b)⁻¹ B_b + R_b.
      for (Eigen::Index b = 0; b < l.track->bodies().count(); ++b) {
        const SecondOrderSystem& body = l.track->bodies().body(b);
        MatrixXcd impedance(body.size(), body.size());
        for (Eigen::Index j = 0; j < body.size(); ++j) {
          VectorXd unit = VectorXd::Unit(body.size(), j), c(body.size()), k(body.size());
          body.damping_times(unit, c);
          body.stiffness_times(unit, k);
          impedance.col(j) = (s * s) * unit.cast<Complex>() + s * c.cast<Complex>() + k.cast<Complex>();
        }
        const MatrixXcd direct =
            body.output_rows().cast<Complex>() * impedance.partialPivLu().solve(body.load().cast<Complex>()) +
            body.static_correction().cast<Complex>();
        // Round-off of a 2n-dimensional eigen-decomposition against an LU solve (measured 1.3e-13).
        EXPECT_LT(relative(l.model->body_receptance(b, s), direct), 1e-12)
            << "body " << b << " at " << f << " Hz";
      }
      // The low-rank formula (6.147) against the assembled system, to round-off (the issue asks 1e-10;
      // measured 1e-13).
      EXPECT_LT(relative(l.model->coupled_receptance(s), l.assembled.receptance(s)), 1e-11)
          << "mu " << mu << " at " << f << " Hz";
      // F from the receptances (6.146) and from the pole expansion (6.148): one formula, two evaluations.
      EXPECT_LT(relative(l.model->expansion().characteristic(s), l.model->characteristic(s)), 1e-12);
    }
  }
}

// The static corrections' series (6.145a): at a real s = σ, R + σR₁ + σ²R₂ is itself a real static
// correction, so the model built with it as R is an independent reference for the coupled receptance with
// the series (its assembled system's direct solve), the rails' frame transformation (eq. 6.131) included.
TEST(LinearisedModel, ResidualSeriesEntersTheReceptancesAsItsValueAtS) {
  ModalBodyData w = wheelset(), r = rail();
  // Not multiples of R, and not symmetric: a transposition or a frame mix-up shows.
  const auto give_series = [](modal::StaticCorrection& c, double tau, double omega) {
    const Eigen::Index n = c.contact.rows();
    c.first_order = tau * c.contact;
    c.first_order(0, n - 1) = 0.3 * tau * c.contact(0, 0);
    c.second_order = -c.contact / (omega * omega);
    c.second_order(n - 1, 1) = 0.2 * c.second_order(0, 0);
  };
  give_series(*w.correction, 2e-5, 2.0 * kPi * 4000.0);
  give_series(*r.correction, 3e-5, 2.0 * kPi * 6000.0);
  const WheelsetTrackModel track(w, r, centred_state(), kSpeed);
  const LinearisedModel model(track.bodies(), wheelset_track_contacts(track, centred_state(), {0.4, 5e-3}));
  const std::vector<ResidualSeries> series = wheelset_track_residual_series(w, r, centred_state());
  for (const double sigma : {-2.0 * kPi * 300.0, 2.0 * kPi * 1500.0}) {
    ModalBodyData w_at = w, r_at = r;
    for (modal::StaticCorrection* c : {&*w_at.correction, &*r_at.correction})
      c->contact += sigma * c->first_order + sigma * sigma * c->second_order;
    const WheelsetTrackModel track_at(w_at, r_at, centred_state(), kSpeed);
    const LinearisedModel model_at(track_at.bodies(),
                                   wheelset_track_contacts(track_at, centred_state(), {0.4, 5e-3}));
    const Complex s(sigma, 0.0);
    const MatrixXcd uncoupled = model.uncoupled_receptance(s, series);
    const MatrixXcd direct = model_at.assembled().receptance(s);
    const double uncoupled_error = relative(uncoupled, model_at.uncoupled_receptance(s)),
                 coupled_error = relative(model.coupled_receptance(uncoupled), direct),
                 without = relative(model.coupled_receptance(s), direct);
    std::printf(
        "[measured] s = %.0f 1/s: uncoupled %.1e, coupled %.1e against the direct solve; without the "
        "series %.1e\n",
        sigma, uncoupled_error, coupled_error, without);
    // The same sums in another order, and a dense solve of another system: round-off, as (6.147)'s 1e-11
    // above.
    EXPECT_LT(uncoupled_error, 1e-13) << sigma;
    EXPECT_LT(coupled_error, 1e-11) << sigma;
    EXPECT_GT(without, 1e-4);  // the series counts
  }
  ModalBodyData truncated = r;
  truncated.correction->first_order.resize(0, 0);
  EXPECT_THROW(wheelset_track_residual_series(w, truncated, centred_state()), InputError);
  EXPECT_THROW(model.uncoupled_receptance(Complex(0.0, 1.0), {series[0]}), InputError);
}

// Every Aberth root against the dense eigenvalues of the assembled state matrix, both ways.
void expect_same_spectrum(const Linearised& l, const RationalRoots& roots) {
  const double balance = std::sqrt(l.assembled.stiffness.norm());
  const MatrixXd a = l.state_matrix(balance);
  const VectorXcd dense = Eigen::EigenSolver<MatrixXd>(a, false).eigenvalues();
  ASSERT_EQ(static_cast<Eigen::Index>(roots.roots.size()), dense.size());
  const double rho = dense.cwiseAbs().maxCoeff(), scale = a.norm();
  for (Eigen::Index i = 0; i < dense.size(); ++i) {
    double nearest = INFINITY;
    for (const CoupledRoot& r : roots.roots) nearest = std::min(nearest, std::abs(r.value - dense(i)));
    // The dense solver is backward stable, its eigenvalues within (condition) ε ‖Ã‖ of the exact ones:
    // 1e-14 ‖Ã‖ allows a condition of ~50 (measured: 2.7e-16 ‖Ã‖); the spin's defective zero pair it finds
    // only to √(ε) ‖Ã‖ (1e-7 ‖Ã‖ allowed).
    EXPECT_LT(nearest, (std::abs(dense(i)) < 1e-6 * rho ? 1e-7 : 1e-14) * scale) << dense(i);
  }
}

TEST(LinearisedModel, EigenvaluesEqualTheAssembledStateMatrixs) {
  for (const double mu : {0.0, 0.4})
    for (const bool damped : {true, false}) {
      const Linearised l(mu, 5e-3, damped);
      const RationalRoots roots = l.model->eigenvalues();
      expect_same_spectrum(l, roots);
      // The spin's double zero: its contact points move along x, which neither the normals see nor, with the
      // slip of an attack angle (lateral), the forces drive: deflated, not lost.
      long deflated = 0;
      for (const CoupledRoot& r : roots.roots) deflated += r.deflated_pole != -1;
      EXPECT_GE(deflated, 2);
    }
}

TEST(LinearisedModel, WithoutFrictionAnUndampedSystemIsMarginallyStable) {
  // μ = 0: the coupling k n nᵀ is symmetric and positive, the undamped bodies conservative, so every
  // eigenvalue is on the imaginary axis (to round-off of ρ); with μ = 0.4 the coupling is not symmetric.
  const Linearised l(0.0, 0.0, false);
  const RationalRoots roots = l.model->eigenvalues();
  double rho = 0.0, largest_real = 0.0;
  for (const CoupledRoot& r : roots.roots) rho = std::max(rho, std::abs(r.value));
  for (const CoupledRoot& r : roots.roots) largest_real = std::max(largest_real, std::abs(r.value.real()));
  // The roots converge to 1e-13 |s| (RationalRootOptions::tolerance) and a real part is a difference of
  // the poles' real parts (zero) and the coupling's: 1e-11 ρ (measured 1.0e-12 ρ).
  EXPECT_LT(largest_real, 1e-11 * rho);
}

TEST(LinearisedModel, ModesAreEigenvectorsOfTheAssembledStateMatrix) {
  const Linearised l(0.4, 5e-3, true);
  const RationalRoots roots = l.model->eigenvalues();
  const std::vector<CoupledMode> modes = l.model->modes(roots, 5000.0);
  ASSERT_GT(modes.size(), 5u);
  const double balance = std::sqrt(l.assembled.stiffness.norm());
  const MatrixXd a = l.state_matrix(balance);
  const double scale = a.norm();
  for (const CoupledMode& m : modes) {
    VectorXcd q(a.rows() / 2);
    Eigen::Index at = 0;
    for (const VectorXcd& c : m.coordinates) q.segment(at, c.size()) = c, at += c.size();
    VectorXcd x(a.rows());
    x << balance * q, m.eigenvalue * q;
    // Backward error of the closed-form eigenvector (6.154) in the balanced coordinates: round-off of ‖Ã‖.
    EXPECT_LT((a.cast<Complex>() * x - m.eigenvalue * x).norm(), 1e-13 * scale * x.norm()) << m.eigenvalue;
    EXPECT_NEAR(m.energy_share.sum(), 1.0, 1e-14);
    EXPECT_GE(m.frequency_hz(), 0.0);
  }
}

TEST(LinearisedModel, AnalyticResponseEqualsTheAssembledSystemsExactIntegration) {
  const Linearised l(0.4, 5e-3, true);
  const RationalRoots roots = l.model->eigenvalues();
  const auto roughness = [](double t, VectorXd& r) {
    r.resize(2);
    r << 1e-6 * std::sin(2.0 * kPi * 480.0 * t) * (1.0 - std::cos(2.0 * kPi * 60.0 * t)),
        0.6e-6 * std::sin(2.0 * kPi * 1300.0 * t) * t / 0.02;
  };
  const TimeGrid grid{.t_end = 0.02, .step = 1e-5, .output_interval = 1e-4};
  const LinearResponse response = analytic_response(*l.model, roots, roughness, grid);
  EXPECT_LT(response.partial_fraction_error, 1e-10);

  const DenseSecondOrderSystem one = approach_system(l);
  const IntegrationResult exact = integrate_decoupled(
      one, [&](double t, VectorXd& f) { roughness(t, f); }, grid, DecoupledOptions{});
  ASSERT_EQ(exact.outputs.cols(), response.approach.cols());
  // Both are exact for the roughness held linear over a step: equal to round-off of 2000 steps' sums
  // (measured 3.6e-15 of the largest approach).
  EXPECT_LT((response.approach - exact.outputs).cwiseAbs().maxCoeff(),
            1e-12 * exact.outputs.cwiseAbs().maxCoeff());
}

TEST(LinearisedModel, SingleWheelOnOneRailLeavesTheOtherRailAlone) {
  const Linearised l(0.0, 0.0, true, {contact::Side::left});
  EXPECT_EQ(l.model->contact_count(), 1);
  const RationalRoots roots = l.model->eigenvalues();
  expect_same_spectrum(l, roots);
  // The right rail's own eigenvalues stay (deflated: no contact sees them).
  long deflated = 0;
  for (const CoupledRoot& r : roots.roots) deflated += r.deflated_pole != -1;
  EXPECT_GE(deflated, 2 + 2 * 3);
}

TEST(LinearisedModel, RefusesFrictionWithoutASlipDirection) {
  EXPECT_THROW(Linearised(0.4, 0.0, true), railmodal::InputError);
  EXPECT_THROW(Linearised(NAN, 1e-3, true), railmodal::InputError);
  EXPECT_THROW(Linearised(0.4, 0.2, true), railmodal::InputError);
}

// The P2 resonance: a rigid wheel mass M moving along the contact normal, on the synthetic rail through the
// Hertz spring k. Its coupled eigenvalue must be the root of the textbook characteristic equation of a mass
// on a spring on the rail's receptance, 1 + k/(M s²) + k nᵀ H_r(s) n = 0, with H_r from the rail's modal sum
// in closed form (its K and C are diagonal) — solved here by a scalar Newton iteration, no pole expansion.
TEST(LinearisedModel, RigidWheelOnTheRailHasTheTextbookP2Resonance) {
  const ModalBodyData r = rail();
  const WheelsetTrackModel track(wheelset(), r, centred_state(), kSpeed);
  const contact::LinearisedContact law = contact::linearised_contact(centred_state().left, {});
  const double mass = 600.0;  // kg: about half a wheelset, the unsprung mass on one rail
  const DenseSecondOrderSystem wheel = rigid_wheel_along_normal(mass, law.normal);
  const CoupledBodies bodies({wheel, track.bodies().body(WheelsetTrackModel::left_rail)});
  const LinearisedModel model(bodies, {{0, 1, 0, 0, 0, 0, law}});

  // The closed form: the left rail's receptance along n, T Φ_c (K − ω² + iωC)⁻¹ Φ_cᵀ Tᵀ + T R Tᵀ.
  const Eigen::Matrix3d axes = centred_state().left.rail_axes;
  const auto rail_normal = [&](Complex s) {
    const modal::ReducedModel& m = r.model;
    Complex sum = 0.0;
    const Eigen::Vector3d local = axes.transpose() * law.normal;
    for (Eigen::Index j = 0; j < m.mode_count(); ++j) {
      const double w = m.omega(j), phi = m.contact_rows.col(j).dot(local);
      sum += phi * phi / (s * s + 2.0 * m.zeta(j) * w * s + w * w);
    }
    return sum + local.dot(r.correction->contact * local);
  };
  // Started well below the bare wheel-on-spring frequency √(k/M).
  const Complex s =
      mass_on_rail_root(mass, law.stiffness, rail_normal, {0.0, std::sqrt(law.stiffness / mass) / 4.0});
  double nearest = INFINITY;
  for (const CoupledRoot& root : model.eigenvalues().roots)
    nearest = std::min(nearest, std::abs(root.value - s));
  // Both to round-off (the Newton root to its 1e-13 and a finite-difference slope; the Aberth root to 1e-13).
  EXPECT_LT(nearest, 1e-10 * std::abs(s)) << "P2 at " << s.imag() / (2.0 * kPi) << " Hz";
  std::printf("P2 resonance %.4f Hz, damping ratio %.4f (mass on the Hertz spring alone: %.1f Hz)\n",
              s.imag() / (2.0 * kPi), -s.real() / std::abs(s), std::sqrt(law.stiffness / mass) / (2.0 * kPi));
}

// Issue 15's identity: the coupled model of §6.7 with its contacts replaced by the linear law (6.138) is the
// linearised model. (a) Newmark on the coupled model and Newmark on this model's assembled system (6.144)
// solve the same implicit equations: equal to round-off; (b) the decoupled FOH on the coupled model converges
// at second order to this model's analytic response (6.156).
struct LinearLawRun {
  Eigen::MatrixXd normal_forces;  // F₃ − N̄ per side (left, right) × samples
};

const double kAttack = 5e-3;

double left_rough(double x) {
  return 1e-6 * (std::sin(2.0 * kPi * x / 0.20) + 0.5 * std::sin(2.0 * kPi * x / 0.12));
}
double right_rough(double x) {
  return 0.7e-6 * std::sin(2.0 * kPi * x / 0.15);
}

LinearLawRun coupled_run(bool newmark, double h, double sampling) {
  const ModalBodyData w = wheelset(), r = rail();
  const WheelsetTrackModel track(w, r, centred_state(), kSpeed);
  const WheelsetTrackSettings settings{
      .speed = kSpeed, .friction_coefficient = 0.4, .law = ContactLaw::linearised, .attack_angle = kAttack};
  WheelRailContacts contacts(track, centred_state(), settings, left_rough, right_rough, h);
  const TimeGrid grid{.t_end = 0.02, .step = h, .output_interval = sampling};
  const CoupledResult result =
      newmark ? integrate_coupled_newmark(track.bodies(), contacts, grid)
              : integrate_coupled_decoupled(track.bodies(), contacts, grid, DecoupledOptions{});
  LinearLawRun out{Eigen::MatrixXd(2, result.forces.cols())};
  for (const contact::Side side : {contact::Side::left, contact::Side::right}) {
    const Eigen::Index row = track.rows(side).rail_load, c = side == contact::Side::left ? 0 : 1;
    const Eigen::Vector3d n =
        (side == contact::Side::left ? centred_state().left : centred_state().right).frame.normal;
    for (Eigen::Index i = 0; i < result.forces.cols(); ++i)
      out.normal_forces(c, i) = -n.dot(result.forces.col(i).segment<3>(row));  // F_rail − F̄ = −ΔF₃ d, n·d = 1
  }
  return out;
}

TEST(LinearisedModel, IsTheCoupledModelWithTheLinearLaw) {
  const Linearised l(0.4, kAttack, true);
  const ContactRoughness roughness = [](double t, VectorXd& r) {
    r.resize(2);
    r << left_rough(kSpeed * t), right_rough(kSpeed * t);
  };
  const double sampling = 1e-4;
  // (a) Newmark, both ways, at 10 µs.
  const DenseSecondOrderSystem approach = approach_system(l);
  const TimeGrid grid{.t_end = 0.02, .step = 1e-5, .output_interval = sampling};
  const IntegrationResult assembled_newmark = integrate_newmark(
      approach, [&](double t, VectorXd& r) { roughness(t, r); }, grid);
  MatrixXd linearised_forces = assembled_newmark.outputs;
  for (Eigen::Index c = 0; c < 2; ++c) linearised_forces.row(c) *= -l.model->contacts()[c].law.stiffness;
  const LinearLawRun coupled = coupled_run(true, 1e-5, sampling);
  const double scale = linearised_forces.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 100.0);  // the roughness does excite: N
  // The same implicit equations in two orders of summation: round-off of 2000 steps (measured ~1e-14).
  EXPECT_LT((coupled.normal_forces - linearised_forces).cwiseAbs().maxCoeff(), 1e-12 * scale);

  // (b) FOH on the coupled model against the analytic response (at 1 µs: its own FOH of the roughness is then
  // 25 times below the coarser runs' error): second order.
  const LinearResponse exact = analytic_response(*l.model, l.model->eigenvalues(), roughness,
                                                 {.t_end = 0.02, .step = 1e-6, .output_interval = sampling});
  std::vector<double> errors;
  for (const double h : {1e-5, 5e-6}) {
    const LinearLawRun foh = coupled_run(false, h, sampling);
    errors.push_back((foh.normal_forces - exact.normal_force).cwiseAbs().maxCoeff() / scale);
  }
  const double order = std::log2(errors[0] / errors[1]);
  std::printf(
      "coupled model with the linear law against the linearised model: Newmark %.2e; FOH %.2e, %.2e, order "
      "%.3f\n",
      (coupled.normal_forces - linearised_forces).cwiseAbs().maxCoeff() / scale, errors[0], errors[1], order);
  EXPECT_GT(order, 1.8);
  EXPECT_LT(order, 2.2);
  EXPECT_LT(errors[1], 1e-3);
}

}  // namespace
}  // namespace railmodal::solver
