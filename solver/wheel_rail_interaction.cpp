// Rigid wheel on the modal rail through a Hertz spring (wheel_rail_interaction.hpp; docs/formulation.md
// §6.2).
#include "solver/wheel_rail_interaction.hpp"

#include <cmath>

#include "common/error.hpp"
#include "common/log.hpp"
#include "solver/decoupled_stepper.hpp"
#include "solver/integration_support.hpp"

namespace railmodal::solver {
namespace {

// The approach δ at the end of a step from δ(F) = β − c (F − P), F = K_H δ₊^{3/2} (6.9): for δ > 0 the
// root of g(δ) = δ + c K_H δ^{3/2} − (β + c P), increasing and convex, so Newton from the upper bound
// δ = β + c P descends monotonically onto it; β + c P ≤ 0 means loss of contact (F = 0, δ = β + c P).
double contact_approach(double beta, double compliance, double preload,
                        const contact::HertzContact& contact) {
  const double bound = beta + compliance * preload;
  if (bound <= 0.0) return bound;
  const double stiffness = compliance * contact.hertz_constant();
  double delta = bound;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double root = std::sqrt(delta);
    const double correction = (delta + stiffness * delta * root - bound) / (1.0 + 1.5 * stiffness * root);
    delta -= correction;
    if (std::abs(correction) <= 4e-16 * bound) return delta;
  }
  throw NumericalError(
      log::cat("wheel/rail contact: the contact equation did not converge (approach ", delta, " m)"));
}

// The rigid wheel m ü = F − P with F linear over the step (exact, as the rail's FOH): u(t + h) =
// u_free + c_w (F_next − P) (6.8).
struct WheelState {
  double displacement = 0.0, velocity = 0.0, acceleration = 0.0;
};

}  // namespace

InteractionResult simulate_wheel_on_rail(const SecondOrderSystem& rail, Index vertical_output,
                                         const contact::HertzContact& contact, const RigidWheel& wheel,
                                         const std::function<double(double)>& roughness, double duration,
                                         double step) {
  if (rail.load_count() != 1)
    throw InputError("wheel/rail interaction: the rail needs exactly one load column");
  if (vertical_output < 0 || vertical_output >= rail.output_count())
    throw InputError("wheel/rail interaction: the vertical contact output is out of range");
  if (!(wheel.mass > 0.0) || !(wheel.preload > 0.0))
    throw InputError("wheel/rail interaction: the wheel mass and the preload must be positive");
  const TimeGrid grid{duration, step, step};
  const OutputGrid out = output_grid(grid, "wheel/rail interaction");
  log::Stopwatch clock;

  // 1. The rail's decoupled FOH stepper and its compliance over a step at the contact (6.7).
  const StateSpaceBasis basis = decoupled_basis(rail, DecoupledOptions{});
  DecoupledStepper stepper(basis, rail, step, LoadHold::first_order);
  const double correction =
      rail.static_correction().size() ? rail.static_correction()(vertical_output, 0) : 0.0;
  const double rail_compliance = -(stepper.end_load_feedthrough()(vertical_output, 0) + correction);
  const double wheel_compliance = step * step / (6.0 * wheel.mass);
  if (!(rail_compliance >= 0.0))
    throw NumericalError(log::cat("wheel/rail interaction: the rail's compliance over a step is ",
                                  rail_compliance, " m/N (the load column must push down)"));
  const double compliance = rail_compliance + wheel_compliance;

  InteractionResult result;
  result.static_approach = contact.approach(wheel.preload);
  const Index samples = out.samples;
  for (VectorXd* series : {&result.time, &result.contact_force, &result.approach, &result.wheel_displacement,
                           &result.rail_displacement, &result.roughness})
    series->resize(samples);

  // 2. Static equilibrium at t = 0 (6.6): rail at rest in increments, F = P, u_w = r(0).
  VectorXd f_now = VectorXd::Zero(1), f_next(1), y(rail.output_count());
  stepper.start(basis, VectorXd::Zero(2 * rail.size()));
  const double r0 = roughness(0.0);
  WheelState u{r0, 0.0, 0.0};
  auto record = [&](Index i, double t, double force, double approach, double rail_displacement, double r) {
    result.time(i) = t, result.contact_force(i) = force, result.approach(i) = approach;
    result.wheel_displacement(i) = u.displacement, result.rail_displacement(i) = rail_displacement;
    result.roughness(i) = r;
    result.lost_contact_steps += force == 0.0;
  };
  record(0, 0.0, wheel.preload, result.static_approach, 0.0, r0);
  result.setup_seconds = clock.lap();

  // 3. Every step: advance without the end load, solve the contact at t + h, add the load (6.9–6.10).
  for (Index i = 1; i < samples; ++i) {
    const double t = out.time(i), r = roughness(t);
    stepper.advance_without_end_load(f_now);
    stepper.write_output(y);
    const double rail_free = y(vertical_output);
    const double wheel_free = u.displacement + step * u.velocity + step * step * u.acceleration / 3.0;
    const double beta = result.static_approach + rail_free - wheel_free + r;
    const double approach = contact_approach(beta, compliance, wheel.preload, contact);
    const double force = contact.force(approach);
    f_next(0) = force - wheel.preload;
    stepper.add_end_load(f_next);
    const double acceleration = f_next(0) / wheel.mass;
    u.displacement = wheel_free + wheel_compliance * f_next(0);
    u.velocity += 0.5 * step * (u.acceleration + acceleration);
    u.acceleration = acceleration;
    f_now.swap(f_next);
    record(i, t, force, approach, rail_free - rail_compliance * f_now(0), r);
  }
  result.stepping_seconds = clock.lap();
  result.diagnostics = basis.diagnostics();
  return result;
}

}  // namespace railmodal::solver
