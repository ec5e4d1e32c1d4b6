// Coupled bodies under a state-dependent load (docs/integrators.md §4.8): the three schemes against an
// assembled linear system (a linear spring between two bodies), conservation of energy, the exactly
// integrated spin mode, a Hertz contact at rest, the shared basis, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/error.hpp"
#include "solver/coupled_integrators.hpp"
#include "solver_test_support.hpp"

namespace railmodal::solver {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

// A modal body (M = I): modes at `hertz`, damping ratio zeta, a skew gyroscopic coupling of `gyro`
// between neighbouring modes (C's skew part does no work).
struct ModalMatrices {
  MatrixXd damping, stiffness;
};
ModalMatrices modal_matrices(const std::vector<double>& hertz, double zeta, double gyro) {
  const Index n = static_cast<Index>(hertz.size());
  ModalMatrices m{MatrixXd::Zero(n, n), MatrixXd::Zero(n, n)};
  for (Index i = 0; i < n; ++i) {
    const double omega = two_pi * hertz[i];
    m.stiffness(i, i) = omega * omega;
    m.damping(i, i) = 2.0 * zeta * omega;
    if (i + 1 < n) m.damping(i, i + 1) = gyro, m.damping(i + 1, i) = -gyro;
  }
  return m;
}

MatrixXd stacked_rows(const MatrixXd& top, const MatrixXd& bottom) {
  MatrixXd m(top.rows() + bottom.rows(), top.cols());
  m << top, bottom;
  return m;
}

// f = [F, -F] on the first load of bodies 0 and 1, F = k (y_1 - y_0 + r(t)) with y_b the first
// displacement output of body b: solved exactly from y = y_free + D f (linear in F).
class SpringLoad final : public StepLoad {
 public:
  SpringLoad(const CoupledBodies& bodies, double k, std::function<double(double)> r)
      : k_(k), r_(std::move(r)) {
    i0_ = bodies.output_offset(0), i1_ = bodies.output_offset(1);
    l0_ = bodies.load_offset(0), l1_ = bodies.load_offset(1);
  }
  void solve(double t, const VectorXd& y_free, const MatrixXd& d, VectorXd& f) override {
    const double gap = y_free(i1_) - y_free(i0_) + r_(t);
    const double per_force = (d(i1_, l0_) - d(i1_, l1_)) - (d(i0_, l0_) - d(i0_, l1_));  // d(y1 - y0)/dF
    const double force = k_ * gap / (1.0 - k_ * per_force);
    f.setZero();
    f(l0_) = force;
    f(l1_) = -force;
  }

 private:
  double k_;
  std::function<double(double)> r_;
  Index i0_, i1_, l0_, l1_;
};

// Two bodies with one load each and two displacement outputs each (row 0 the spring's end), optional
// static corrections; their assembly with the spring (series compliance included) for a prescribed r(t).
struct SpringCase {
  ModalMatrices m0 = modal_matrices({20, 60, 110, 170}, 0.02, 5.0);
  ModalMatrices m1 = modal_matrices({15, 45, 90}, 0.03, -3.0);
  MatrixXd b0 = test::random_matrix(4, 1, 11), b1 = test::random_matrix(3, 1, 12);
  MatrixXd y0 = test::random_matrix(2, 4, 13), y1 = test::random_matrix(2, 3, 14);
  MatrixXd r0, r1;  // 2 x 1 or empty
  double k = 2e4;
  DenseSecondOrderSystem body0() const { return {MatrixXd(), m0.damping, m0.stiffness, b0, y0, r0}; }
  DenseSecondOrderSystem body1() const { return {MatrixXd(), m1.damping, m1.stiffness, b1, y1, r1}; }

  // F = k (y1 - y0 + r), y_b = Y_b q_b + R_b f_b with f = (F, -F): F (1 + k (ρ0 + ρ1)) = k (L q + r),
  // L = [-Y0_0, Y1_0]: the spring in series with the contact compliances ρ_b = R_b(0, 0) (4.66).
  double series_stiffness() const {
    const double rho = (r0.size() ? r0(0, 0) : 0.0) + (r1.size() ? r1(0, 0) : 0.0);
    return k / (1.0 + k * rho);
  }
  // The assembled system: q = [q0; q1], K + k_e (-P L) with P = [B0; -B1], load k_e P r(t); outputs in the
  // coupled layout's displacement rows: y0 = Y0 q0 + R0 F, y1 = Y1 q1 - R1 F, F = k_e (L q + r).
  DenseSecondOrderSystem assembled() const {
    const double ke = series_stiffness();
    MatrixXd c = MatrixXd::Zero(7, 7), kk = MatrixXd::Zero(7, 7), p = MatrixXd::Zero(7, 1), l(1, 7);
    c.topLeftCorner(4, 4) = m0.damping, c.bottomRightCorner(3, 3) = m1.damping;
    kk.topLeftCorner(4, 4) = m0.stiffness, kk.bottomRightCorner(3, 3) = m1.stiffness;
    p << b0, -b1;
    l << -y0.row(0), y1.row(0);
    kk -= ke * p * l;
    MatrixXd y = MatrixXd::Zero(4, 7), r = MatrixXd::Zero(4, 1);
    y.topLeftCorner(2, 4) = y0, y.bottomRightCorner(2, 3) = y1;
    if (r0.size()) y.topRows(2) += ke * r0 * l, r.topRows(2) = ke * r0;
    if (r1.size()) y.bottomRows(2) -= ke * r1 * l, r.bottomRows(2) = -ke * r1;
    return {MatrixXd(), c, kk, ke * p, y, r};
  }
};

double roughness(double t) {
  return 1e-3 * (std::sin(two_pi * 50.0 * t) + 0.5 * std::cos(two_pi * 23.0 * t));
}
const LoadFunction roughness_load = [](double t, VectorXd& f) { f(0) = roughness(t); };

// The coupled displacement rows (layout: y0 at 0-1, z0 at 2-3, y1 at 4-5, z1 at 6-7) as the assembled rows.
MatrixXd coupled_displacements(const CoupledResult& r) {
  return stacked_rows(r.outputs.middleRows(0, 2), r.outputs.middleRows(4, 2));
}

using test::relative_max;

class SpringCoupling : public ::testing::TestWithParam<bool> {  // with static corrections or not
 protected:
  SpringCase spring_case() const {
    SpringCase c;
    if (!GetParam()) return c;
    c.r0 = 1e-5 * test::random_matrix(2, 1, 15), c.r1 = 1e-5 * test::random_matrix(2, 1, 16);
    c.r0(0, 0) = std::abs(c.r0(0, 0)), c.r1(0, 0) = std::abs(c.r1(0, 0));  // compliances: positive
    return c;
  }
};

// Both Newmark runs solve the same implicit equations for a_{n+1} (4.57), so they agree to round-off
// (measured 2e-15). The per-body and the assembled effective matrices differ, so rounding differs and
// grows over the 1000 steps: 1e-12 leaves that margin and is 7 orders below the scheme's own error at
// this step (~5e-5 relative).
TEST_P(SpringCoupling, NewmarkEqualsNewmarkOfAssembledSystem) {
  const SpringCase c = spring_case();
  const auto body0 = c.body0(), body1 = c.body1();
  const CoupledBodies bodies({body0, body1});
  SpringLoad load(bodies, c.k, roughness);
  const TimeGrid grid{0.1, 1e-4, 1e-4};
  const CoupledResult coupled = integrate_coupled_newmark(bodies, load, grid);
  const IntegrationResult assembled = integrate_newmark(c.assembled(), roughness_load, grid);
  const double difference = relative_max(coupled_displacements(coupled), assembled.outputs);
  std::printf("Newmark coupled vs assembled (R %s): %.2e\n", GetParam() ? "on" : "off", difference);
  EXPECT_LT(difference, 1e-12);
  EXPECT_EQ(coupled.steps, 1000);
  EXPECT_EQ(coupled.load_evaluations, 1001);
  // The velocity rows obey the trapezoidal rule (4.15): z_{n+1} + z_n = 2/h (Yq_{n+1} - Yq_n), Yq = y - R f.
  const MatrixXd r = bodies.static_feedthrough().topRows(2);
  double worst = 0.0, scale = 0.0;
  for (Index i = 0; i + 1 < coupled.time.size(); ++i) {
    const VectorXd yq0 = coupled.outputs.col(i).head(2) - r * coupled.forces.col(i);
    const VectorXd yq1 = coupled.outputs.col(i + 1).head(2) - r * coupled.forces.col(i + 1);
    const VectorXd lhs = coupled.outputs.col(i).segment(2, 2) + coupled.outputs.col(i + 1).segment(2, 2);
    worst = std::max(worst, (lhs - 2.0 / grid.step * (yq1 - yq0)).cwiseAbs().maxCoeff());
    scale = std::max(scale, lhs.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9 * scale);  // a difference quotient of round-off: 1e-16 / h relative, margin
}

// The decoupled scheme against the assembled system's accurate solution (Dormand-Prince at RelTol
// 1e-12 on the assembled system, whose own error is ~1e-11): FOH with the load solved at t + h stays
// second order, ZOH first order (4.50). Steps 1e-4 … 2.5e-5 (ω_max h = 0.13 … 0.03).
std::vector<double> decoupled_orders(const SpringCase& c, LoadHold hold) {
  const auto body0 = c.body0(), body1 = c.body1();
  const CoupledBodies bodies({body0, body1});
  const DecoupledOptions options;
  const CoupledBases bases(bodies, options);
  const TimeGrid reference_grid{0.2, 0.0, 1e-3};
  DormandPrinceOptions tight;
  tight.relative_tolerance = 1e-12, tight.absolute_tolerance = 1e-16;
  const IntegrationResult reference =
      integrate_dormand_prince(c.assembled(), roughness_load, reference_grid, tight);
  std::vector<double> errors, orders;
  for (int level = 0; level < 3; ++level) {
    SpringLoad load(bodies, c.k, roughness);
    const double h = 1e-4 / (1 << level);
    const CoupledResult r = integrate_coupled_decoupled(bodies, bases, load, {0.2, h, 1e-3}, hold);
    errors.push_back(relative_max(coupled_displacements(r), reference.outputs));
    std::printf("coupled %s: h = %.3g, error %.3e", hold == LoadHold::first_order ? "FOH" : "ZOH", h,
                errors.back());
    if (level > 0) {
      orders.push_back(std::log2(errors[level - 1] / errors[level]));
      std::printf(", observed order %.3f", orders.back());
    }
    std::printf("\n");
  }
  return orders;
}

TEST_P(SpringCoupling, DecoupledFohIsSecondOrder) {
  for (double order : decoupled_orders(spring_case(), LoadHold::first_order)) EXPECT_NEAR(order, 2.0, 0.1);
}

TEST_P(SpringCoupling, DecoupledZohIsFirstOrder) {
  for (double order : decoupled_orders(spring_case(), LoadHold::zero_order)) EXPECT_NEAR(order, 1.0, 0.1);
}

// Dormand-Prince with the load solved at every stage (4.60) against the assembled system's Dormand-Prince
// at the same tight tolerance: both ~1e-11 from the exact solution; 1e-9 bounds their difference. Its
// velocity rows are the reference for the decoupled FOH's, which converge at order 2.
TEST_P(SpringCoupling, DormandPrinceMatchesAssembledAndFohVelocitiesConverge) {
  const SpringCase c = spring_case();
  const auto body0 = c.body0(), body1 = c.body1();
  const CoupledBodies bodies({body0, body1});
  DormandPrinceOptions tight;
  tight.relative_tolerance = 1e-12, tight.absolute_tolerance = 1e-16;
  SpringLoad load(bodies, c.k, roughness);
  const CoupledResult coupled = integrate_coupled_dormand_prince(bodies, load, {0.2, 0.0, 1e-3}, tight);
  const IntegrationResult assembled =
      integrate_dormand_prince(c.assembled(), roughness_load, {0.2, 0.0, 1e-3}, tight);
  const double difference = relative_max(coupled_displacements(coupled), assembled.outputs);
  std::printf("Dormand-Prince coupled vs assembled: %.2e\n", difference);
  EXPECT_LT(difference, 1e-9);
  // (4.62): one solve per stage (the first at t = 0) and one per sample.
  EXPECT_EQ(coupled.load_evaluations, 1 + 6 * (coupled.steps + coupled.rejected_steps) + coupled.time.size());
  const MatrixXd reference_velocity =
      stacked_rows(coupled.outputs.middleRows(2, 2), coupled.outputs.middleRows(6, 2));
  const CoupledBases bases(bodies, {});
  std::vector<double> errors;
  for (double h : {1e-4, 5e-5}) {
    SpringLoad step_load(bodies, c.k, roughness);
    const CoupledResult r =
        integrate_coupled_decoupled(bodies, bases, step_load, {0.2, h, 1e-3}, LoadHold::first_order);
    errors.push_back(relative_max(stacked_rows(r.outputs.middleRows(2, 2), r.outputs.middleRows(6, 2)),
                                  reference_velocity));
  }
  std::printf("FOH velocity errors %.3e, %.3e: order %.3f\n", errors[0], errors[1],
              std::log2(errors[0] / errors[1]));
  EXPECT_NEAR(std::log2(errors[0] / errors[1]), 2.0, 0.1);
}

INSTANTIATE_TEST_SUITE_P(StaticCorrection, SpringCoupling, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "corrected" : "uncorrected"; });

// ---- energy of the free, undamped coupled system ----

// Outputs [c_b^T; I] so that the samples hold the contact row and every modal coordinate and velocity;
// loads c_b (the spring acts along the contact row). Skew gyroscopic C, symmetric K, no damping.
struct FreeBody {
  ModalMatrices m;
  MatrixXd contact;  // n x 1
  DenseSecondOrderSystem system() const {
    const Index n = contact.rows();
    return {MatrixXd(), m.damping, m.stiffness, contact,
            stacked_rows(contact.transpose(), MatrixXd::Identity(n, n))};
  }
};

// E = Σ_b (|v_b|² + q_bᵀ K_b q_b) / 2 + k (y_1 - y_0)² / 2 at every sample.
VectorXd energy(const CoupledResult& r, const std::vector<FreeBody>& bodies, double k) {
  VectorXd e(r.time.size());
  for (Index i = 0; i < r.time.size(); ++i) {
    double total = 0.0;
    Index at = 0;
    std::vector<double> contact;
    for (const FreeBody& b : bodies) {
      const Index n = b.contact.rows(), ny = n + 1;
      const VectorXd q = r.outputs.col(i).segment(at + 1, n), v = r.outputs.col(i).segment(at + ny + 1, n);
      total += 0.5 * (v.squaredNorm() + q.dot(b.m.stiffness * q));
      contact.push_back(r.outputs(at, i));
      at += 2 * ny;
    }
    e(i) = total + 0.5 * k * std::pow(contact[1] - contact[0], 2);
  }
  return e;
}

// Newmark (β = 1/4, γ = 1/2) conserves this quadratic energy exactly for a linear spring (4.58): with
// q_{n+1} - q_n = h/2 (v_n + v_{n+1}) and v_{n+1} - v_n = h/2 (a_n + a_{n+1}) the energy change is
// -h/4 v̄ᵀ C v̄ (zero for skew C) when the total stiffness is symmetric, so only rounding remains (1e-12 of
// E over 2000 steps). The decoupled FOH's drift is its discretisation error: O(h²), checked by its ratio.
TEST(CoupledEnergy, FreeUndampedSystemConservesEnergy) {
  const std::vector<FreeBody> free = {
      {modal_matrices({30, 80, 140}, 0.0, 20.0), test::random_matrix(3, 1, 21)},
      {modal_matrices({25, 95}, 0.0, -10.0), test::random_matrix(2, 1, 22)}};
  const auto s0 = free[0].system(), s1 = free[1].system();
  const CoupledBodies bodies({s0, s1});
  const double k = 3e4;
  const InitialStates start = {{VectorXd::Zero(3), VectorXd::Ones(3)},
                               {VectorXd::Constant(2, 1e-3), VectorXd::Zero(2)}};
  const auto spread = [&](const CoupledResult& r) {
    const VectorXd e = energy(r, free, k);
    return (e.array() - e(0)).abs().maxCoeff() / e(0);
  };
  SpringLoad newmark_load(bodies, k, [](double) { return 0.0; });
  const double newmark = spread(integrate_coupled_newmark(bodies, newmark_load, {0.2, 1e-4, 1e-3}, start));
  std::printf("energy drift: Newmark %.2e\n", newmark);
  EXPECT_LT(newmark, 1e-12);
  const CoupledBases bases(bodies, {});
  std::vector<double> drift;
  for (double h : {2e-4, 1e-4}) {
    SpringLoad load(bodies, k, [](double) { return 0.0; });
    drift.push_back(spread(
        integrate_coupled_decoupled(bodies, bases, load, {0.2, h, 1e-3}, LoadHold::first_order, start)));
  }
  std::printf("energy drift: FOH %.2e (h = 2e-4), %.2e (h = 1e-4)\n", drift[0], drift[1]);
  EXPECT_LT(drift[0], 1e-2);                              // (ω h)² ~ 1e-2 at the highest coupled frequency
  EXPECT_NEAR(std::log2(drift[0] / drift[1]), 2.0, 0.3);  // O(h²); 0.3: the drift is a maximum over samples
}

// ---- the spin: a zero-frequency mode, a Jordan block of the state matrix ----

// A constant load on every coordinate of the body.
class ConstantLoad final : public StepLoad {
 public:
  explicit ConstantLoad(VectorXd f) : f_(std::move(f)) {}
  void solve(double, const VectorXd&, const MatrixXd&, VectorXd& f) override { f = f_; }

 private:
  VectorXd f_;
};

// Coordinate 0 is the spin: K's row and column and C's row zero, C's column not (the spin's velocity
// drives the others, as the gyroscopic terms do), so the body is one uncoupled block containing a
// Jordan block at 0. Under a constant modal load F0 the spin follows F0 t²/2 and its rate F0 t exactly:
// the decoupled scheme through its exact block (4.12), Newmark because the trapezoidal rule is exact for
// a constant acceleration. 1e-12: rounding over 1000 steps of a quadratic.
TEST(CoupledSpin, ZeroFrequencyModeGrowsExactly) {
  ModalMatrices m = modal_matrices({0.0, 40.0, 90.0}, 0.0, 0.0);
  m.damping(1, 1) = 2.0, m.damping(2, 2) = 4.0;
  m.damping(1, 0) = 30.0, m.damping(2, 0) = -12.0, m.damping(1, 2) = 5.0, m.damping(2, 1) = -5.0;
  const MatrixXd load = (MatrixXd(3, 1) << 2.0, 0.7, -0.4).finished();
  const DenseSecondOrderSystem wheelset(MatrixXd(), m.damping, m.stiffness, load, MatrixXd::Identity(1, 3));
  const CoupledBodies bodies({wheelset});
  const double force = 1.5, spin_load = 2.0 * force;
  const TimeGrid grid{0.1, 1e-4, 1e-3};
  const auto check = [&](const CoupledResult& r, const char* scheme) {
    double error = 0.0, rate_error = 0.0;
    for (Index i = 0; i < r.time.size(); ++i) {
      const double t = r.time(i);
      error = std::max(error, std::abs(r.outputs(0, i) - spin_load * t * t / 2.0));
      rate_error = std::max(rate_error, std::abs(r.outputs(1, i) - spin_load * t));
    }
    std::printf("spin %s: error %.2e of %.3g, rate error %.2e\n", scheme, error, spin_load * 0.005,
                rate_error);
    EXPECT_LT(error, 1e-12 * spin_load * 0.1 * 0.1 / 2.0) << scheme;
    EXPECT_LT(rate_error, 1e-12 * spin_load * 0.1) << scheme;
  };
  ConstantLoad constant(VectorXd::Constant(1, force));
  const CoupledResult decoupled = integrate_coupled_decoupled(bodies, constant, grid, {});
  check(decoupled, "decoupled FOH");
  EXPECT_GE(decoupled.diagnostics["bases"][0]["exact_block"]["size"], 2) << decoupled.diagnostics.dump(1);
  check(integrate_coupled_newmark(bodies, constant, grid), "Newmark");
}

// ---- a one-sided Hertz spring at rest in its static equilibrium ----

// Body 0 (a wheel) pressed by a preload P onto body 1 (a rail) through F = k_H δ₊^{3/2}, δ = δ0 - y0 + y1
// (y_b the first displacement output, up): f = (F - P, -F). Solved by safeguarded Newton on F.
class HertzLoad final : public StepLoad {
 public:
  HertzLoad(
      const CoupledBodies& bodies, double k_h, double preload, double gap,
      std::function<double(double)> roughness = [](double) { return 0.0; })
      : k_h_(k_h),
        preload_(preload),
        gap_(gap),
        roughness_(std::move(roughness)),
        i0_(bodies.output_offset(0)),
        i1_(bodies.output_offset(1)),
        l0_(bodies.load_offset(0)),
        l1_(bodies.load_offset(1)) {}
  void solve(double t, const VectorXd& y_free, const MatrixXd& d, VectorXd& f) override {
    // δ(F) = α - c F from y = y_free + D f with f = (F - P, -F).
    const double alpha = gap_ + roughness_(t) - (y_free(i0_) - d(i0_, l0_) * preload_) +
                         (y_free(i1_) - d(i1_, l0_) * preload_);
    const double c = (d(i0_, l0_) - d(i0_, l1_)) - (d(i1_, l0_) - d(i1_, l1_));
    f.setZero();
    f(l0_) = hertz_force(alpha, c) - preload_;
    f(l1_) = -(f(l0_) + preload_);
  }
  // F = k_H (α - c F)₊^{3/2}: g(F) = F - k_H (α - cF)^{3/2} increasing for c ≥ 0; Newton from F = 0 (or the
  // bisection bounds).
  double hertz_force(double alpha, double c) const {
    if (!(alpha > 0.0)) return 0.0;
    double low = 0.0, high = k_h_ * std::pow(alpha, 1.5), force = high;
    for (int iteration = 0; iteration < 200; ++iteration) {
      const double delta = alpha - c * force;
      const double g = force - (delta > 0.0 ? k_h_ * std::pow(delta, 1.5) : 0.0);
      (g > 0.0 ? high : low) = force;
      const double slope = 1.0 + (delta > 0.0 ? 1.5 * k_h_ * c * std::sqrt(delta) : 0.0);
      double next = force - g / slope;
      if (!(next > low && next < high)) next = 0.5 * (low + high);
      if (std::abs(next - force) <= 1e-15 * high) return next;
      force = next;
    }
    return force;
  }

 private:
  double k_h_, preload_, gap_;
  std::function<double(double)> roughness_;
  Index i0_, i1_, l0_, l1_;
};

// The static state, from the bodies' static compliances (the test's own algebra, not a scheme): with
// g_b = Y_b K_b^-1 B_b, y0 = g0 (F - P) (+ R0 (F - P)), y1 = -g1 F (+ ...), δ = δ0 - y0 + y1 and
// F = k_H δ^{3/2}. Every scheme must keep it to round-off (1e-11 of the static deflection).
TEST(CoupledHertz, StaticEquilibriumStaysAtRest) {
  SpringCase c;
  c.r0 = 1e-6 * test::random_matrix(2, 1, 31), c.r1 = 1e-6 * test::random_matrix(2, 1, 32);
  c.r0(0, 0) = std::abs(c.r0(0, 0)), c.r1(0, 0) = std::abs(c.r1(0, 0));
  c.b0.col(0) = c.y0.row(0).transpose(),
  c.b1.col(0) = c.y1.row(0).transpose();  // loads along the contact rows
  const auto wheel = c.body0(), rail = c.body1();
  const CoupledBodies bodies({wheel, rail});
  const double k_h = 1e7, preload = 50.0, gap = 1e-3;
  const VectorXd static0 = c.m0.stiffness.ldlt().solve(c.b0), static1 = c.m1.stiffness.ldlt().solve(c.b1);
  const double g0 = c.y0.row(0).dot(static0) + c.r0(0, 0), g1 = c.y1.row(0).dot(static1) + c.r1(0, 0);
  // δ = δ0 - g0 (F - P) - g1 F = (δ0 + g0 P) - (g0 + g1) F.
  HertzLoad law(bodies, k_h, preload, gap);
  const double force = law.hertz_force(gap + g0 * preload, g0 + g1);
  ASSERT_GT(force, 0.0);
  const InitialStates rest = {{static0 * (force - preload), VectorXd::Zero(4)},
                              {-static1 * force, VectorXd::Zero(3)}};
  const double scale = std::abs(static0(0) * (force - preload)) + std::abs(static1(0) * force);
  const TimeGrid grid{0.05, 1e-4, 1e-3};
  const auto check = [&](const CoupledResult& r, const char* scheme) {
    const MatrixXd drift = r.outputs.colwise() - r.outputs.col(0);
    const double force_drift = (r.forces.row(0).array() - r.forces(0, 0)).abs().maxCoeff();
    std::printf("Hertz at rest, %s: output drift %.2e of %.2e, force drift %.2e of %.3g N\n", scheme,
                drift.cwiseAbs().maxCoeff(), scale, force_drift, force);
    EXPECT_LT(drift.cwiseAbs().maxCoeff(), 1e-11 * scale) << scheme;
    EXPECT_LT(force_drift, 1e-11 * force) << scheme;
    EXPECT_NEAR(r.forces(0, 0) + preload, force, 1e-12 * force) << scheme;
  };
  check(integrate_coupled_decoupled(bodies, law, grid, {}, rest), "decoupled FOH");
  DecoupledOptions zoh;
  zoh.hold = LoadHold::zero_order;
  check(integrate_coupled_decoupled(bodies, law, grid, zoh, rest), "decoupled ZOH");
  check(integrate_coupled_newmark(bodies, law, grid, rest), "Newmark");
  // At rest the error estimate is round-off, so ode45 grows the step 5x a step; capped at 1 ms
  // (ω_max h ≈ 1.1, inside its stability region) the round-off is not amplified: at its default cap
  // (t_end / 10, ω h ≈ 5) it grows until the error control sees it at the tolerance (2e-5 here).
  DormandPrinceOptions stable;
  stable.max_step = 1e-3;
  check(integrate_coupled_dormand_prince(bodies, law, {0.05, 0.0, 1e-3}, stable, rest), "Dormand-Prince");
}

// The orders with a non-linear load: the same Hertz contact rolling over a roughness of 0.6 of the static
// approach (50 and 23 Hz), from rest at the static state, without loss of contact (the kink of δ₊ would
// spoil every order). Reference: coupled Dormand-Prince at RelTol 1e-12 (its error ~1e-11, far below the
// fixed-step errors). FOH stays second order with the force solved at t + h (4.50), Newmark too; ZOH is
// first order but reaches its asymptotic range only below ~1e-5 here (its held force lags the contact
// resonance: observed 1.19, 1.09 from 2.5e-5), so it starts at 1.25e-5. ±0.1 on the observed orders.
TEST(CoupledHertz, OrdersWithNonLinearContact) {
  SpringCase c;
  c.r0 = 1e-6 * test::random_matrix(2, 1, 31), c.r1 = 1e-6 * test::random_matrix(2, 1, 32);
  c.r0(0, 0) = std::abs(c.r0(0, 0)), c.r1(0, 0) = std::abs(c.r1(0, 0));
  c.b0.col(0) = c.y0.row(0).transpose(), c.b1.col(0) = c.y1.row(0).transpose();
  const auto wheel = c.body0(), rail = c.body1();
  const CoupledBodies bodies({wheel, rail});
  const double k_h = 1e7, preload = 50.0, gap = 1e-3;
  const double approach = std::pow(preload / k_h, 2.0 / 3.0);
  const auto rough = [approach](double t) {
    return 0.6 * approach * (std::sin(two_pi * 50.0 * t) + 0.5 * std::sin(two_pi * 23.0 * t));
  };
  HertzLoad at_rest(bodies, k_h, preload, gap);
  const VectorXd static0 = c.m0.stiffness.ldlt().solve(c.b0), static1 = c.m1.stiffness.ldlt().solve(c.b1);
  const double g0 = c.y0.row(0).dot(static0) + c.r0(0, 0), g1 = c.y1.row(0).dot(static1) + c.r1(0, 0);
  const double force = at_rest.hertz_force(gap + g0 * preload, g0 + g1);
  const InitialStates start = {{static0 * (force - preload), VectorXd::Zero(4)},
                               {-static1 * force, VectorXd::Zero(3)}};
  DormandPrinceOptions tight;
  tight.relative_tolerance = 1e-12, tight.absolute_tolerance = 1e-16;
  HertzLoad reference_law(bodies, k_h, preload, gap, rough);
  const CoupledResult reference =
      integrate_coupled_dormand_prince(bodies, reference_law, {0.1, 0.0, 1e-3}, tight, start);
  const double swing = (reference.forces.row(0).maxCoeff() - reference.forces.row(0).minCoeff()) / force;
  std::printf("Hertz rolling: force swing %.2f of the static force\n", swing);
  EXPECT_GT(swing, 0.3);  // the contact's non-linearity matters over the run
  EXPECT_GT(reference.forces.row(0).minCoeff(), -preload);  // F > 0: in contact throughout
  const CoupledBases bases(bodies, {});
  const auto orders = [&](const char* name, const std::function<CoupledResult(StepLoad&, double)>& run,
                          double largest_step = 1e-4) {
    std::vector<double> errors;
    for (double h : {largest_step, largest_step / 2, largest_step / 4}) {
      HertzLoad law(bodies, k_h, preload, gap, rough);
      errors.push_back(relative_max(run(law, h).forces.row(0), reference.forces.row(0)));
    }
    const double first = std::log2(errors[0] / errors[1]), second = std::log2(errors[1] / errors[2]);
    std::printf("Hertz rolling, %s: force errors %.3e, %.3e, %.3e; orders %.3f, %.3f\n", name, errors[0],
                errors[1], errors[2], first, second);
    return std::pair{first, second};
  };
  const auto decoupled = [&](LoadHold hold) {
    return [&, hold](StepLoad& law, double h) {
      return integrate_coupled_decoupled(bodies, bases, law, {0.1, h, 1e-3}, hold, start);
    };
  };
  const auto [foh1, foh2] = orders("decoupled FOH", decoupled(LoadHold::first_order));
  EXPECT_NEAR(foh1, 2.0, 0.1);
  EXPECT_NEAR(foh2, 2.0, 0.1);
  const auto [zoh1, zoh2] = orders("decoupled ZOH", decoupled(LoadHold::zero_order), 1.25e-5);
  EXPECT_NEAR(zoh1, 1.0, 0.1);
  EXPECT_NEAR(zoh2, 1.0, 0.1);
  const auto [nm1, nm2] = orders("Newmark", [&](StepLoad& law, double h) {
    return integrate_coupled_newmark(bodies, law, {0.1, h, 1e-3}, start);
  });
  EXPECT_NEAR(nm1, 2.0, 0.1);
  EXPECT_NEAR(nm2, 2.0, 0.1);
}

// ---- bodies sharing a linear part ----

// The outer rail as a BodySystem on the inner rail's linear part against a separately built system with
// the same matrices: one eigen-decomposition instead of two, one set of Newmark matrices, and the same
// results (the same LAPACK calls on the same matrices: equal to the last bit; 1e-14 allows a reordering of
// sums by a different thread schedule).
TEST(CoupledSharing, SharedLinearPartDecomposesOnceAndAgrees) {
  SpringCase c;
  c.m1 = c.m0;
  c.b1 = test::random_matrix(4, 1, 41), c.y1 = test::random_matrix(2, 4, 42);
  c.r1 = 1e-5 * test::random_matrix(2, 1, 43);
  const auto inner = c.body0();
  const BodySystem outer(inner, c.b1, c.y1, c.r1);
  const DenseSecondOrderSystem outer_copy(MatrixXd(), c.m0.damping, c.m0.stiffness, c.b1, c.y1, c.r1);
  const CoupledBodies shared({inner, outer}), separate({inner, outer_copy});
  EXPECT_EQ(shared.linear_parts().size(), 1u);
  EXPECT_EQ(separate.linear_parts().size(), 2u);
  const CoupledBases shared_bases(shared, {}), separate_bases(separate, {});
  EXPECT_EQ(shared_bases.count(), 1);
  EXPECT_EQ(separate_bases.count(), 2);
  const TimeGrid grid{0.05, 1e-4, 1e-3};
  SpringLoad a(shared, c.k, roughness), b(separate, c.k, roughness);
  const CoupledResult r_shared =
      integrate_coupled_decoupled(shared, shared_bases, a, grid, LoadHold::first_order);
  const CoupledResult r_separate =
      integrate_coupled_decoupled(separate, separate_bases, b, grid, LoadHold::first_order);
  EXPECT_LT(relative_max(r_shared.outputs, r_separate.outputs), 1e-14);
  SpringLoad a2(shared, c.k, roughness), b2(separate, c.k, roughness);
  const CoupledResult n_shared = integrate_coupled_newmark(shared, a2, grid);
  const CoupledResult n_separate = integrate_coupled_newmark(separate, b2, grid);
  EXPECT_EQ(n_shared.diagnostics["effective_matrix_sets"], 1);
  EXPECT_LT(relative_max(n_shared.outputs, n_separate.outputs), 1e-14);
}

// ---- bad input ----

template <typename Error, typename Call>
void expect_error_naming(Call&& call, const std::string& words) {
  try {
    call();
    ADD_FAILURE() << "no error; expected one naming \"" << words << "\"";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

class WrongSizeLoad final : public StepLoad {
 public:
  explicit WrongSizeLoad(double value) : value_(value) {}
  void solve(double, const VectorXd&, const MatrixXd&, VectorXd& f) override {
    if (std::isnan(value_))
      f.setConstant(value_);
    else
      f = VectorXd::Zero(f.size() + 1);
  }

 private:
  double value_;
};

TEST(CoupledInput, BadInputIsNamed) {
  SpringCase c;
  const auto body0 = c.body0(), body1 = c.body1();
  expect_error_naming<InputError>([] { CoupledBodies({}); }, "no bodies");
  MatrixXd bad_rows = c.y1;
  bad_rows(1, 2) = std::nan("");
  const DenseSecondOrderSystem nan_body(MatrixXd(), c.m1.damping, c.m1.stiffness, c.b1, bad_rows);
  expect_error_naming<InputError>([&] { CoupledBodies({body0, nan_body}); }, "body 1's output rows Y");
  expect_error_naming<InputError>([&] { BodySystem(body0, c.b1, c.y0); }, "load matrix B");
  const CoupledBodies bodies({body0, body1});
  SpringLoad load(bodies, c.k, roughness);
  const TimeGrid grid{0.01, 1e-4, 1e-3};
  expect_error_naming<InputError>([&] { integrate_coupled_newmark(bodies, load, grid, {InitialState{}}); },
                                  "1 initial states for 2 bodies");
  expect_error_naming<InputError>(
      [&] {
        integrate_coupled_newmark(bodies, load, grid, {InitialState{}, {VectorXd::Zero(4), {}}});
      },
      "(body 1): initial displacement has 4 entries");
  expect_error_naming<InputError>(
      [&] {
        integrate_coupled_newmark(bodies, load, {0.01, 3e-4, 1e-3});
      },
      "not an integer multiple of step");
  WrongSizeLoad wrong(0.0), nan_load(std::nan(""));
  expect_error_naming<InputError>([&] { integrate_coupled_dormand_prince(bodies, wrong, grid, {}); },
                                  "coupled load returned 3 forces");
  expect_error_naming<NumericalError>([&] { integrate_coupled_decoupled(bodies, nan_load, grid, {}); },
                                      "non-finite force");
  const auto body1_copy = c.body1();  // the same matrices, another linear part
  const CoupledBodies other({body0, body1_copy});
  const CoupledBases bases(other, {});
  expect_error_naming<InputError>(
      [&] { integrate_coupled_decoupled(bodies, bases, load, grid, LoadHold::first_order); },
      "the bases were built for other bodies");
}

}  // namespace
}  // namespace railmodal::solver
