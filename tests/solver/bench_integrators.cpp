// Per-step cost of the integrators on a dense modal model of m = 200
// coordinates (the coupled wheelset/rail size class of formulation §4):
// modal frequencies 10 Hz .. 5 kHz, 2% damping, gyroscopic and circulatory
// coupling, 3 loaded and 3 output rows. Not a test; run by hand:
//   build/tests/solver/solver_bench [m]
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>

#include "solver/integrators.hpp"
#include "solver_test_support.hpp"

using namespace railmodal::solver;

int main(int argc, char** argv) {
  // 1. The model.
  const Index m = argc > 1 ? std::atoi(argv[1]) : 200;
  const VectorXd omega = 2.0 * std::numbers::pi * VectorXd::LinSpaced(m, 10.0, 5000.0);
  const MatrixXd skew = test::random_matrix(m, m, 1);
  const MatrixXd k = MatrixXd(omega.cwiseAbs2().asDiagonal()) + 1e3 * test::random_matrix(m, m, 2);
  const MatrixXd c = MatrixXd((0.04 * omega).asDiagonal()) + 5.0 * (skew - skew.transpose());
  const DenseSecondOrderSystem system(MatrixXd(), c, k, test::random_matrix(m, 3, 3),
                                      test::random_matrix(3, m, 4));
  const LoadFunction load = [](double t, VectorXd& f) { f << 1.0, std::sin(600.0 * t), t; };

  // 2. 20000 steps of 10 us (omega_max h = 0.31), outputs every step and every
  // 10th; the fastest of 5 runs (the machine is shared).
  const double h = 1e-5;
  const auto report = [](const char* name, const std::function<IntegrationResult()>& run) {
    IntegrationResult best;
    double best_ns = 1e300;
    for (int repeat = 0; repeat < 5; ++repeat) {
      IntegrationResult r = run();
      const double ns = 1e9 * r.stepping_seconds / static_cast<double>(r.steps);
      if (ns < best_ns) best_ns = ns, best = std::move(r);
    }
    std::printf("%-28s setup %7.3f s  %9.0f ns/step  (%ld steps, %ld rejected)\n", name, best.setup_seconds,
                best_ns, best.steps, best.rejected_steps);
  };
  DecoupledOptions zoh;
  zoh.hold = LoadHold::zero_order;
  for (const double interval : {h, 10 * h}) {
    const TimeGrid grid{0.2, h, interval};
    std::printf("m = %ld, output every %g steps\n", static_cast<long>(m), interval / h);
    report("decoupled FOH", [&] { return integrate_decoupled(system, load, grid, {}); });
    report("decoupled ZOH", [&] { return integrate_decoupled(system, load, grid, zoh); });
    report("Newmark", [&] { return integrate_newmark(system, load, grid); });
  }
  report("Dormand-Prince (ode45 dflt)", [&] {
    return integrate_dormand_prince(system, load, {0.02, 0.0, h}, {});
  });

  // 3. Cross-check at this size over 20 ms against Dormand-Prince at RelTol 1e-10.
  const TimeGrid check_grid{0.02, h, 10 * h};
  const auto decoupled = integrate_decoupled(system, load, check_grid, {});
  const auto newmark = integrate_newmark(system, load, check_grid);
  DormandPrinceOptions tight;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-18;
  const auto reference = integrate_dormand_prince(system, load, check_grid, tight);
  const auto& d = decoupled.diagnostics;
  std::printf(
      "decoupled: max eigenvalue condition %s, cond(V) ~ %.3g, biorthogonality %.2g, eigen residual %.2g\n",
      d["max_eigenvalue_condition"].dump().c_str(), d["estimated_condition_V"].get<double>(),
      d["biorthogonality_residual"].get<double>(), d["eigen_residual"].get<double>());
  for (Index row = 0; row < 3; ++row)
    std::printf("output %ld: discrepancy vs DP(1e-10): decoupled FOH %.2e, Newmark %.2e, (DP %ld steps)\n",
                static_cast<long>(row),
                discrepancy(test::output_series(decoupled, row), test::output_series(reference, row)),
                discrepancy(test::output_series(newmark, row), test::output_series(reference, row)),
                reference.steps);
  return 0;
}
