// The coupled wheelset/two-rail model under the linearised contact law (docs/formulation.md §6.7, eqs. 6.138–
// 6.139b) on the small bodies of synthetic_bodies.hpp, checked against what it was not derived from:
// (1) Newmark on the coupled model equals Newmark on the linear system the test assembles on paper (6.139)
// from the bodies' modal data and the two contacts' laws alone, and the decoupled FOH converges to that
// system's accurate solution at second order; (2) without damping and friction the free coupled system keeps
// its quadratic energy (6.139a); (3) under a constant roughness step, from the static equilibrium, the
// wheelset's spin coordinate grows as g t²/2 with g from the equilibrium's forces (6.139b).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "contact/linearised_contact.hpp"
#include "contact/wheel_rail_contact.hpp"
#include "modal/solid_element.hpp"
#include "solver/coupled_integrators.hpp"
#include "solver/wheelset_track.hpp"
#include "solver_test_support.hpp"
#include "synthetic_bodies.hpp"

namespace railmodal::solver {
namespace {

using contact::Side;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using test::relative_max;
using namespace synthetic;

constexpr std::array<Side, 2> kSides{Side::left, Side::right};  // contact c: 0 the left, 1 the right
constexpr Index kOutputs = 12;  // 6 wheelset, 3 per rail: the contact nodes' x, y, z (model frame)

// The three bodies stacked, q = [η_w; η_left; η_right]; outputs and loads in the order of the coupled
// layout (wheelset: right wheel x, y, z, then the left's; left rail; right rail), B = Yᵀ; and the contacts'
// linear laws as the matrices of (6.139): s = Qᵀ y − r, f = P s.
struct StackedModel {
  MatrixXd damping, stiffness;  // C, K (n × n)
  MatrixXd rows, correction;    // Y (12 × n), R (12 × 12)
  MatrixXd gap_rows, forces;    // Q, P (12 × 2)
  Vector2d stiffness_of;        // k of each contact
  std::array<Vector3d, 2> normal;
};

// Built from the bodies' modal data (ω, ζ, Φ_c, R) and the rails' axes, not from the model's systems.
StackedModel stacked(const ModalBodyData& wheelset, const ModalBodyData& rail,
                     const contact::WheelsetQuasiStaticState& state,
                     const contact::LinearisationSettings& law) {
  const Index mw = wheelset.model.mode_count(), mr = rail.model.mode_count(), n = mw + 2 * mr;
  StackedModel s{MatrixXd::Zero(n, n),
                 MatrixXd::Zero(n, n),
                 MatrixXd::Zero(kOutputs, n),
                 MatrixXd::Zero(kOutputs, kOutputs),
                 MatrixXd::Zero(kOutputs, 2),
                 MatrixXd::Zero(kOutputs, 2),
                 Vector2d::Zero(),
                 {}};
  const auto place = [&](const modal::ReducedModel& m, const MatrixXd& rows, const MatrixXd& r, Index mode,
                         Index output) {
    for (Index i = 0; i < m.mode_count(); ++i) {
      const double w = m.rigid(i) ? 0.0 : m.omega(i);  // a rigid mode's ω is exactly zero (6.130)
      s.stiffness(mode + i, mode + i) = w * w;
      s.damping(mode + i, mode + i) = 2.0 * m.zeta(i) * w;
    }
    s.rows.block(output, mode, rows.rows(), rows.cols()) = rows;
    s.correction.block(output, output, r.rows(), r.cols()) = r;
  };
  place(wheelset.model, wheelset.model.contact_rows, wheelset.correction->contact, 0, 0);
  const std::array<const contact::QuasiStaticContact*, 2> contacts{&state.left, &state.right};
  for (int c = 0; c < 2; ++c) {
    const Matrix3d& t = contacts[c]->rail_axes;  // (6.131)
    place(rail.model, t * rail.model.contact_rows, t * rail.correction->contact * t.transpose(), mw + c * mr,
          6 + 3 * c);
    const contact::LinearisedContact l = contact::linearised_contact(*contacts[c], law);
    const Index wheel = c == 0 ? 3 : 0, on_rail = 6 + 3 * c;
    s.stiffness_of(c) = l.stiffness;
    s.normal[c] = l.normal;
    s.gap_rows.col(c).segment<3>(wheel) = l.normal;
    s.gap_rows.col(c).segment<3>(on_rail) = -l.normal;
    s.forces.col(c).segment<3>(wheel) = -l.stiffness * l.force_direction;
    s.forces.col(c).segment<3>(on_rail) = l.stiffness * l.force_direction;
  }
  return s;
}

// (6.139): s = (I − QᵀRP)⁻¹ (QᵀY q − r), so q̈ + C q̇ + (K − Yᵀ P A⁻¹ QᵀY) q = −Yᵀ P A⁻¹ r with A = I − QᵀRP;
// outputs y = (Y + R P A⁻¹ QᵀY) q − R P A⁻¹ r (rows 0–11) and F₃ − N̄ = −k s (rows 12, 13). Load: r(t).
DenseSecondOrderSystem assembled(const StackedModel& s) {
  const MatrixXd a_inverse =
      (Eigen::Matrix2d::Identity() - s.gap_rows.transpose() * s.correction * s.forces).inverse();
  const MatrixXd pa = s.forces * a_inverse, gap = s.gap_rows.transpose() * s.rows, b = s.rows.transpose();
  const Index n = s.stiffness.rows();
  MatrixXd y(kOutputs + 2, n), r(kOutputs + 2, 2);
  y << s.rows + s.correction * pa * gap, -(s.stiffness_of.asDiagonal() * a_inverse * gap);
  r << -s.correction * pa, s.stiffness_of.asDiagonal() * a_inverse;
  return {MatrixXd(), s.damping, s.stiffness - b * pa * gap, -b * pa, y, r};
}

// The coupled run's samples as the assembled system's outputs: the contact nodes' displacements, then the
// normal forces' deviations F₃ − N̄ = −n·(F_rail − F̄) (n·d = 1, 6.138).
MatrixXd as_assembled_outputs(const WheelsetTrackModel& model, const StackedModel& s,
                              const CoupledResult& r) {
  const CoupledBodies& b = model.bodies();
  MatrixXd out(kOutputs + 2, r.time.size());
  out.topRows(6) = r.outputs.middleRows(b.output_offset(WheelsetTrackModel::wheelset), 6);
  out.middleRows(6, 3) = r.outputs.middleRows(b.output_offset(WheelsetTrackModel::left_rail), 3);
  out.middleRows(9, 3) = r.outputs.middleRows(b.output_offset(WheelsetTrackModel::right_rail), 3);
  for (int c = 0; c < 2; ++c)
    out.row(kOutputs + c) =
        -s.normal[c].transpose() * r.forces.middleRows(model.rows(kSides[c]).rail_load, 3);
  return out;
}

// Different roughness on the two rails, zero at x = 0 (no jump at the start): wavelengths 0.20 and 0.12 m on
// the left, 0.15 and 0.09 m on the right (417–926 Hz at V), around the coupled resonances.
double left_roughness(double x) {
  return 1e-6 * (std::sin(2.0 * kPi * x / 0.20) + 0.5 * std::sin(2.0 * kPi * x / 0.12));
}
double right_roughness(double x) {
  return 1e-6 * (0.7 * std::sin(2.0 * kPi * x / 0.15) - 0.4 * std::sin(2.0 * kPi * x / 0.09));
}
LoadFunction roughness_load(const RailRoughness& left, const RailRoughness& right) {
  return [left, right](double t, VectorXd& f) { f << left(kSpeed * t), right(kSpeed * t); };
}

enum class Scheme { newmark, foh };

struct LinearRun {
  CoupledResult result;
  long newton_iterations = 0;
};

LinearRun run(const WheelsetTrackModel& model, const contact::WheelsetQuasiStaticState& state,
              const WheelsetTrackSettings& settings, const RailRoughness& left, const RailRoughness& right,
              Scheme scheme, const TimeGrid& grid, const InitialStates& initial = {}) {
  WheelRailContacts contacts(model, state, settings, left, right, grid.step);
  LinearRun out;
  out.result = scheme == Scheme::newmark
                   ? integrate_coupled_newmark(model.bodies(), contacts, grid, initial)
                   : integrate_coupled_decoupled(model.bodies(), contacts, grid, DecoupledOptions{}, initial);
  out.newton_iterations = contacts.newton_iterations();
  return out;
}

const WheelsetTrackSettings kLinearLaw{.speed = kSpeed,
                                       .friction_coefficient = 0.4,  // DATA.md §1
                                       .law = ContactLaw::linearised,
                                       .attack_angle = 5e-3};  // tangential rows: d = n + μ t₂

// (1a) Newmark on the coupled model and Newmark on the assembled system solve the same implicit equations
// (the contacts' forces at t_{n+1} consistent with q_{n+1}), so they differ by round-off alone: the contact
// solve is exact after its one Newton step, and the two orders of summation differ (measured 2e-15 of the
// displacements, 6e-15 of the normal forces over the 4000 steps). 1e-12 leaves that margin and is nine orders
// below the scheme's own error at this step (FOH's 4e-5 at 5e-6 below; Newmark's is of its size).
TEST(WheelsetTrackLinear, NewmarkEqualsNewmarkOfTheAssembledSystem) {
  const ModalBodyData w = wheelset(), r = rail();
  const WheelsetTrackModel model(w, r, centred_state(), kSpeed);
  const StackedModel s = stacked(w, r, centred_state(), {.friction_coefficient = 0.4, .attack_angle = 5e-3});
  ASSERT_GT(std::abs(s.forces.col(0).segment<3>(6).y()), 0.3 * s.stiffness_of(0));  // μ k e_y: active
  const TimeGrid grid{.t_end = 0.02, .step = 5e-6, .output_interval = 5e-6};
  const LinearRun coupled =
      run(model, centred_state(), kLinearLaw, left_roughness, right_roughness, Scheme::newmark, grid);
  const IntegrationResult reference =
      integrate_newmark(assembled(s), roughness_load(left_roughness, right_roughness), grid);
  const MatrixXd ours = as_assembled_outputs(model, s, coupled.result);
  const double displacements = relative_max(ours.topRows(kOutputs), reference.outputs.topRows(kOutputs));
  const double forces = relative_max(ours.bottomRows(2), reference.outputs.bottomRows(2));
  const double per_solve =
      static_cast<double>(coupled.newton_iterations) / static_cast<double>(coupled.result.load_evaluations);
  std::printf(
      "Newmark coupled vs assembled: displacements %.2e, normal forces %.2e (swing %.3g N); "
      "%.2f Newton iterations per solve\n",
      displacements, forces, reference.outputs.bottomRows(2).cwiseAbs().maxCoeff(), per_solve);
  EXPECT_LT(displacements, 1e-12);
  EXPECT_LT(forces, 1e-12);
  EXPECT_LE(per_solve, 2.0);  // one step and the evaluation that confirms it (6.138)
  EXPECT_GT(reference.outputs.bottomRows(2).cwiseAbs().maxCoeff(), 100.0);  // the roughness does excite
}

// (1b) The decoupled FOH on the coupled model against the assembled system's accurate solution (Dormand–
// Prince at RelTol 1e-12, its error ~1e-11, far below the FOH's): second order (4.50), steps 2e-5 … 5e-6
// (ω h ≤ 0.13 at the highest coupled frequency, 1.05 kHz). The orders within [1.8, 2.2].
TEST(WheelsetTrackLinear, DecoupledFohConvergesAtSecondOrder) {
  const ModalBodyData w = wheelset(), r = rail();
  const WheelsetTrackModel model(w, r, centred_state(), kSpeed);
  const StackedModel s = stacked(w, r, centred_state(), {.friction_coefficient = 0.4, .attack_angle = 5e-3});
  DormandPrinceOptions tight;
  tight.relative_tolerance = 1e-12, tight.absolute_tolerance = 1e-18;
  const double duration = 0.02, sampling = 1e-4;
  const IntegrationResult reference = integrate_dormand_prince(
      assembled(s), roughness_load(left_roughness, right_roughness), {duration, 0.0, sampling}, tight);
  std::vector<double> errors;
  for (const double h : {2e-5, 1e-5, 5e-6}) {
    const LinearRun r_h = run(model, centred_state(), kLinearLaw, left_roughness, right_roughness,
                              Scheme::foh, {duration, h, sampling});
    const MatrixXd ours = as_assembled_outputs(model, s, r_h.result);
    errors.push_back(relative_max(ours.topRows(kOutputs), reference.outputs.topRows(kOutputs)));
    const double force_error = relative_max(ours.bottomRows(2), reference.outputs.bottomRows(2));
    std::printf("FOH h = %.1e: displacement error %.3e, normal force error %.3e", h, errors.back(),
                force_error);
    if (errors.size() > 1) std::printf(", order %.3f", std::log2(errors[errors.size() - 2] / errors.back()));
    std::printf("\n");
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    EXPECT_GE(order, 1.8);
    EXPECT_LE(order, 2.2);
  }
}

// One sample of the three bodies stacked in StackedModel's order: displacements y, velocities z, forces f.
struct StackedSample {
  VectorXd y, z, f;
};
StackedSample stacked_sample(const CoupledBodies& b, const CoupledResult& r, Index sample) {
  StackedSample out{VectorXd(kOutputs), VectorXd(kOutputs), VectorXd(kOutputs)};
  Index at = 0;
  for (Index body = 0; body < b.count(); ++body) {
    const Index ny = b.body(body).output_count();
    out.y.segment(at, ny) = r.outputs.col(sample).segment(b.output_offset(body), ny);
    out.z.segment(at, ny) = r.outputs.col(sample).segment(b.velocity_offset(body), ny);
    out.f.segment(at, ny) = r.forces.col(sample).segment(b.load_offset(body), ny);
    at += ny;
  }
  return out;
}

// The modal coordinates and velocities of every body: y − R f = Y q and z = Y q̇, Y of full column rank
// (the energy's wheelset has an observable left-wheel mode; the spin alone has x rows).
struct ModalState {
  VectorXd q, v;
};
ModalState modal_state(const StackedModel& s, const StackedSample& x) {
  const auto decomposition = s.rows.colPivHouseholderQr();
  return {decomposition.solve(x.y - s.correction * x.f), decomposition.solve(x.z)};
}

// (6.139a) on smooth rails: E = ½ q̇ᵀq̇ + ½ qᵀKq + ½ Σ k_c s_c² + ½ fᵀRf, with s_c = n_c·(y_wheel − y_rail)
// from the outputs (the static correction's deflection R f included) and f the contact forces on the bodies.
double energy(const StackedModel& s, const StackedSample& x) {
  const ModalState m = modal_state(s, x);
  const Vector2d gap = s.gap_rows.transpose() * x.y;
  return 0.5 * (m.v.squaredNorm() + m.q.dot(s.stiffness * m.q) + gap.dot(s.stiffness_of.cwiseProduct(gap)) +
                x.f.dot(s.correction * x.f));
}

// (2) The free coupled system without damping or friction (μ = 0: d = n, the contact a spring k n nᵀ in
// series with the static corrections' compliance; the synthetic bodies have no gyroscopic terms), excited by
// a short bump on each rail (sin², 0.5 ms on the left, 0.3 ms of 0.6 its height on the right), then on smooth
// rails. Newmark's average acceleration conserves the quadratic energy of a linear undamped symmetric system
// exactly (4.58), so after the bump only rounding moves it; the decoupled FOH's drift is its O(h²) error.
TEST(WheelsetTrackLinear, FreeUndampedSystemKeepsItsEnergy) {
  ModalBodyData w = wheelset(0.0);
  w.model.contact_rows(4, 4) = 0.05;  // the left-wheel mode moves the node laterally too: Y of full rank
  const ModalBodyData r = rail(0.0);
  const WheelsetTrackModel model(w, r, centred_state(), kSpeed);
  const StackedModel s = stacked(w, r, centred_state(), {});
  const auto bump = [](double length, double height) {
    return [=](double x) { return x < length ? height * std::pow(std::sin(kPi * x / length), 2) : 0.0; };
  };
  const double pulse = 0.5e-3;
  const RailRoughness left = bump(kSpeed * pulse, 2e-6), right = bump(kSpeed * 0.3e-3, 1.2e-6);
  const WheelsetTrackSettings frictionless{.speed = kSpeed, .law = ContactLaw::linearised};
  const auto drift = [&](Scheme scheme, double h) {
    const LinearRun run_h = run(model, centred_state(), frictionless, left, right, scheme, {0.02, h, 1e-4});
    const CoupledResult& result = run_h.result;
    double first = 0.0, spread = 0.0;
    for (Index i = 0; i < result.time.size(); ++i) {
      if (result.time(i) < pulse) continue;
      const double e = energy(s, stacked_sample(model.bodies(), result, i));
      if (first == 0.0) first = e;
      spread = std::max(spread, std::abs(e - first));
    }
    return spread / first;
  };
  const double newmark = drift(Scheme::newmark, 5e-6);
  const double foh_coarse = drift(Scheme::foh, 1e-5), foh_fine = drift(Scheme::foh, 5e-6);
  std::printf("energy drift after the bump: Newmark %.2e; FOH %.3e (h = 1e-5), %.3e (h = 5e-6), order %.3f\n",
              newmark, foh_coarse, foh_fine, std::log2(foh_coarse / foh_fine));
  EXPECT_LT(newmark, 1e-12);  // rounding over 4000 steps (measured 6e-15); without ½fᵀRf the drift is 8e-2
  EXPECT_LT(foh_coarse, 1e-2);
  EXPECT_NEAR(std::log2(foh_coarse / foh_fine), 2.0, 0.3);  // O(h²); 0.3: the drift is a maximum over samples
}

// The centred state with r_ref = r₀, the taping line's radius: the wheelset spins slower than free rolling on
// the geometry's radii, so both wheels slip backward, ξ̄₁ = 2.0e-4 (formulation §6.6): the linearised creep
// force is longitudinal, d = n − μ t₁.
const contact::WheelsetQuasiStaticState& braking_state() {
  static const contact::WheelsetQuasiStaticState state = [] {
    const modal::SolidMaterial steel;
    return contact::quasi_static_state(
        s1002_on_uic60(), {.rail_load = 120e3,  // DATA.md §1's axle load
                           .youngs_modulus = steel.young,
                           .poisson_ratio = steel.poisson,
                           .reference_rolling_radius = s1002_on_uic60().wheel().taping_line_radius});
  }();
  return state;
}

// (3) A constant roughness step under both rails (1 µm left, 0.5 µm right), μ = 0.4, from the static
// equilibrium of the other coordinates: the contact forces are constant, their longitudinal part μ (F₃ − N̄)
// drives the spin, whose contact rows are along x, normal to n, so it does not feed back (the spin column of
// the assembled K is zero). Then η̈_spin = g, g = (−YᵀPA⁻¹ r − K_a q_eq)_spin (6.139b): η = g t²/2 exactly.
// The decoupled scheme steps the spin's Jordan block with its exact exponential and holds the constant force
// exactly; Newmark's average acceleration is exact for a constant acceleration too. Round-off alone remains,
// accumulated over the 10⁴ steps (measured 1.4e-12 of the final η with FOH, 4e-13 of η̇ with Newmark): 1e-11.
// A spin left at the eigensolver's ω ~ 1e-3 rad/s (not zeroed, 6.130) would be off by ω²t²/12 = 8e-10.
TEST(WheelsetTrackLinear, SpinGrowsAsTheClosedForm) {
  const contact::WheelsetQuasiStaticState& state = braking_state();
  ASSERT_GT(state.left.creepage.longitudinal, 1e-4);
  const ModalBodyData w = wheelset(), r = rail();
  const WheelsetTrackModel model(w, r, state, kSpeed);
  const StackedModel s = stacked(w, r, state, {.friction_coefficient = 0.4});
  const DenseSecondOrderSystem system = assembled(s);
  const Vector2d step(1e-6, 0.5e-6);
  // The assembled K (= K − Yᵀ P A⁻¹ QᵀY) and load (−Yᵀ P A⁻¹) from the system's own operations.
  const Index n = system.size();
  MatrixXd k(n, n);
  for (Index j = 0; j < n; ++j) {
    VectorXd out(n);
    system.stiffness_times(VectorXd::Unit(n, j), out);
    k.col(j) = out;
  }
  ASSERT_LE(k.col(0).cwiseAbs().maxCoeff(), 1e-12 * k.cwiseAbs().maxCoeff());  // the spin does not feed back
  const VectorXd load = system.load() * step;
  VectorXd q = VectorXd::Zero(n);
  q.tail(n - 1) = k.bottomRightCorner(n - 1, n - 1).partialPivLu().solve(load.tail(n - 1));
  const double g = load(0) - k.row(0).dot(q);
  ASSERT_GT(std::abs(g), 1.0);  // a spin acceleration (1/√kg·N) worth checking
  const Index mw = w.model.mode_count(), mr = r.model.mode_count();
  const InitialStates equilibrium = {{q.head(mw), {}}, {q.segment(mw, mr), {}}, {q.tail(mr), {}}};
  const RailRoughness left = [&](double) { return step(0); }, right = [&](double) { return step(1); };
  const WheelsetTrackSettings braking{
      .speed = kSpeed, .friction_coefficient = 0.4, .law = ContactLaw::linearised};
  const double duration = 0.1;
  for (const Scheme scheme : {Scheme::foh, Scheme::newmark}) {
    const char* name = scheme == Scheme::foh ? "decoupled FOH" : "Newmark";
    const CoupledResult result =
        run(model, state, braking, left, right, scheme, {duration, 1e-5, 1e-3}, equilibrium).result;
    double error = 0.0, rate_error = 0.0;
    for (Index i = 0; i < result.time.size(); ++i) {
      const ModalState m = modal_state(s, stacked_sample(model.bodies(), result, i));
      const double t = result.time(i);
      error = std::max(error, std::abs(m.q(0) - g * t * t / 2.0));
      rate_error = std::max(rate_error, std::abs(m.v(0) - g * t));
    }
    const double final_spin = g * duration * duration / 2.0, final_rate = g * duration;
    std::printf("spin, %s: η error %.2e of %.4g, η' error %.2e of %.4g\n", name, error, final_spin,
                rate_error, final_rate);
    EXPECT_LT(error, 1e-11 * std::abs(final_spin)) << name;
    EXPECT_LT(rate_error, 1e-11 * std::abs(final_rate)) << name;
  }
}

// Bad settings are named: the non-steady theory and the linear law, an attack angle under the Hertz law, and
// the linear law's own checks (μ > 0 with no slip to give its direction).
TEST(WheelsetTrackLinear, BadSettingsAreNamed) {
  const ModalBodyData w = wheelset(), r = rail();
  const WheelsetTrackModel model(w, r, centred_state(), kSpeed);
  const auto refused = [&](const WheelsetTrackSettings& settings, const std::string& words) {
    try {
      WheelRailContacts(model, centred_state(), settings, left_roughness, right_roughness, 5e-6);
      ADD_FAILURE() << "no error; expected one naming \"" << words << "\"";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  WheelsetTrackSettings exact = kLinearLaw;
  exact.creep = CreepModel::exact_nonsteady;
  refused(exact, "creep 'exact'");
  refused({.speed = kSpeed, .friction_coefficient = 0.4, .attack_angle = 5e-3}, "attack_angle");
  refused({.speed = kSpeed, .friction_coefficient = 0.4, .law = ContactLaw::linearised},
          "give an attack_angle");
  WheelsetTrackSettings nan_angle = kLinearLaw;
  nan_angle.attack_angle = std::nan("");
  refused(nan_angle, "attack_angle");
}

}  // namespace
}  // namespace railmodal::solver
