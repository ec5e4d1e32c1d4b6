// The ode45 loop of docs/integrators.md §4.6 for any first-order problem y' = F(t, y): shared by the
// prescribed-load integrator (4.19) and the coupled bodies (4.60). Internal to railmodal_solver.
#pragma once

#include "common/log.hpp"
#include "solver/integration_support.hpp"

namespace railmodal::solver {

class FirstOrderProblem {
 public:
  virtual ~FirstOrderProblem() = default;
  // dy = F(t, y); called at every stage, no allocation.
  virtual void derivative(double t, const VectorXd& y, VectorXd& dy) = 0;
  // An output sample at t. Between steps only the first interpolated_size() entries of y are valid (the
  // continuous extension (4.23) evaluates only those).
  virtual void sample(double t, const VectorXd& y) = 0;
  virtual Index interpolated_size() const = 0;
  // The step to t with state y is accepted; the last derivative() call was F(t, y) (FSAL). Also called
  // once at t = 0 after the first derivative.
  virtual void accept(double /*t*/, const VectorXd& /*y*/) {}
};

// dy = [v; M^-1 (B f - C v - K q)] for y = [q; v] (4.19); `work` n entries, no allocation.
void first_order_derivative(const SecondOrderSystem& system, ConstVectorRef f, ConstVectorRef y, VectorRef dy,
                            VectorRef work);

struct DormandPrinceRun {
  long steps = 0, rejected_steps = 0;
  double setup_seconds = 0.0, stepping_seconds = 0.0;  // `clock` laps: until the first step, the loop
  nlohmann::json diagnostics;                          // tolerances and step sizes
};

// Integrates from y0 at t = 0 to the last sample of `out`, sampling every out.interval (4.23)–(4.24).
// `step` > 0: the initial step, else ode45's rule (4.22). Throws InputError on bad tolerances and
// NumericalError when the step size underflows or the solution becomes non-finite.
DormandPrinceRun run_dormand_prince(FirstOrderProblem& problem, VectorXd y0, const OutputGrid& out,
                                    double step, const DormandPrinceOptions& options, log::Stopwatch& clock);

}  // namespace railmodal::solver
