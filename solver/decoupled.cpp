// Decoupled exponential integrator (docs/integrators.md §4.2-§4.4).
#include "common/log.hpp"
#include "solver/decoupled_stepper.hpp"
#include "solver/integration_support.hpp"

namespace railmodal::solver {
namespace {

const std::string scheme = "decoupled integrator";

}  // namespace

IntegrationResult integrate_decoupled(const SecondOrderSystem& system, const LoadFunction& load,
                                      const TimeGrid& grid, const DecoupledOptions& options,
                                      const InitialState& initial) {
  log::Stopwatch clock;
  // 1. Grid, initial state, eigenbasis of the state matrix and the stepper.
  const OutputGrid out = output_grid(grid, scheme);
  const Index k_out = steps_per_output(grid, scheme);
  const VectorXd x0 = initial_state_vector(initial, system.size(), scheme);
  const StateSpaceBasis basis = decoupled_basis(system, options);
  DecoupledStepper stepper(basis, system, grid.step, options.hold);

  // 2. Stepping: one load evaluation per step, outputs every k_out steps.
  CountedLoad load_at(load, system.load_count());
  OutputRecorder recorder(system, out.samples);
  VectorXd f_now(system.load_count()), f_next(system.load_count());
  load_at(0.0, f_now);
  stepper.start(basis, x0);
  const auto write = [&](auto& column) { stepper.write_output(column); };
  recorder.record(0.0, f_now, write);
  const double setup_seconds = clock.lap();
  const Index steps = (out.samples - 1) * k_out;
  for (Index j = 1; j <= steps; ++j) {
    const double t = static_cast<double>(j) * grid.step;
    load_at(t, f_next);
    stepper.step(f_now, f_next);
    f_now.swap(f_next);
    if (j % k_out == 0) recorder.record(t, f_now, write);
  }

  // 3. Result and diagnostics.
  IntegrationResult result = recorder.take_result(steps, load_at, setup_seconds, clock.lap());
  result.diagnostics = basis.diagnostics();
  result.diagnostics["scheme"] = "decoupled";
  result.diagnostics["hold"] = options.hold == LoadHold::zero_order ? "zero_order" : "first_order";
  result.diagnostics["step"] = grid.step;
  return result;
}

}  // namespace railmodal::solver
