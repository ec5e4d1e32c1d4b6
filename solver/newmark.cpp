// Newmark average acceleration (docs/integrators.md §4.5).
#include "common/log.hpp"
#include "solver/integration_support.hpp"

namespace railmodal::solver {
namespace {

const std::string scheme = "Newmark integrator";

// q, v, a at one time level and the work vectors of (4.15)-(4.17).
struct NewmarkState {
  explicit NewmarkState(Index n) : q(n), v(n), a(n), work(n) {}
  VectorXd q, v, a, work;
};

}  // namespace

IntegrationResult integrate_newmark(const SecondOrderSystem& system, const LoadFunction& load,
                                    const TimeGrid& grid, const InitialState& initial) {
  log::Stopwatch clock;
  // 1. Grid, effective matrix S = M + h/2 C + h^2/4 K factorised once (4.16), block by block (4.16a).
  const OutputGrid out = output_grid(grid, scheme);
  const Index k_out = steps_per_output(grid, scheme);
  const Index n = system.size();
  const double h = grid.step;
  const auto effective = system.effective_response(1.0, 0.5 * h, 0.25 * h * h);

  // 2. Initial state and consistent acceleration M a0 = B f(0) - C v0 - K q0 (4.17).
  const VectorXd x0 = initial_state_vector(initial, n, scheme);
  NewmarkState s(n);
  s.q = x0.head(n);
  s.v = x0.tail(n);
  CountedLoad load_at(load, system.load_count());
  OutputRecorder recorder(system, out.samples);
  VectorXd f(system.load_count());
  load_at(0.0, f);
  system.unbalanced_force(f, s.v, s.q, s.a, s.work);
  system.mass_solve_in_place(s.a);
  const auto write = [&](auto& column) { column.noalias() = system.output_rows() * s.q; };
  recorder.record(0.0, f, write);
  const double setup_seconds = clock.lap();

  // 3. Stepping (4.15): predictors in place, the acceleration from them (4.16), correctors.
  const Index steps = (out.samples - 1) * k_out;
  for (Index j = 1; j <= steps; ++j) {
    const double t = static_cast<double>(j) * h;
    load_at(t, f);
    s.q += h * s.v + (0.25 * h * h) * s.a;
    s.v += (0.5 * h) * s.a;
    effective->solve(f, s.v, s.q, s.a);
    s.q += (0.25 * h * h) * s.a;
    s.v += (0.5 * h) * s.a;
    if (j % k_out == 0) recorder.record(t, f, write);
  }

  IntegrationResult result = recorder.take_result(steps, load_at, setup_seconds, clock.lap());
  result.diagnostics = {{"scheme", "newmark"}, {"beta", 0.25}, {"gamma", 0.5}, {"step", h}};
  return result;
}

}  // namespace railmodal::solver
