// Adaptive Dormand-Prince 5(4) with MATLAB ode45's controls
// (docs/integrators.md §4.6).
#include <array>
#include <cmath>
#include <limits>

#include "common/error.hpp"
#include "common/log.hpp"
#include "solver/dormand_prince_core.hpp"

namespace railmodal::solver {
namespace {

const std::string scheme = "Dormand-Prince integrator";
constexpr int stages = 7;
constexpr double order_exponent = 1.0 / 5.0;  // ode45's pow

// ode45's tableau (4.20): stage nodes, coefficients a_ij (row i uses stages
// j < i; row 6 is the 5th-order solution), error weights E and the
// continuous extension BI (4.23).
constexpr std::array<double, stages> node = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
constexpr std::array<std::array<double, stages - 1>, stages> coupling = {{
    {},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84},
}};
constexpr std::array<double, stages> error_weight = {
    71.0 / 57600, 0.0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
constexpr std::array<std::array<double, 4>, stages> continuous_extension = {{
    {1.0, -183.0 / 64, 37.0 / 12, -145.0 / 128},
    {0.0, 0.0, 0.0, 0.0},
    {0.0, 1500.0 / 371, -1000.0 / 159, 1000.0 / 371},
    {0.0, -125.0 / 32, 125.0 / 12, -375.0 / 64},
    {0.0, 9477.0 / 3392, -729.0 / 106, 25515.0 / 6784},
    {0.0, -11.0 / 7, 11.0 / 3, -55.0 / 28},
    {0.0, 3.0 / 2, -4.0, 5.0 / 2},
}};

using Stages = std::array<VectorXd, stages>;

// MATLAB's eps(t): the spacing of doubles at |t|.
double spacing(double t) {
  return std::nextafter(std::abs(t), std::numeric_limits<double>::infinity()) - std::abs(t);
}

// y' = [v; M^-1 (B f(t) - C v - K q)] with y = [q; v] (4.19); samples y = Y q + R f, with the load
// evaluated once more at each sample time when R is present (counted).
class PrescribedLoadProblem final : public FirstOrderProblem {
 public:
  PrescribedLoadProblem(const SecondOrderSystem& system, CountedLoad& load, Index samples)
      : system_(system),
        load_(load),
        recorder_(system, samples),
        f_(system.load_count()),
        f_sample_(VectorXd::Zero(system.load_count())),
        work_(system.size()) {}

  void derivative(double t, const VectorXd& y, VectorXd& dy) override {
    load_(t, f_);
    first_order_derivative(system_, f_, y, dy, work_);
  }
  void sample(double t, const VectorXd& y) override {
    if (system_.static_correction().size() != 0) load_(t, f_sample_);
    const auto q = y.head(system_.size());
    recorder_.record(t, f_sample_, [&](auto& column) { column.noalias() = system_.output_rows() * q; });
  }
  Index interpolated_size() const override { return system_.size(); }
  OutputRecorder& recorder() { return recorder_; }

 private:
  const SecondOrderSystem& system_;
  CountedLoad& load_;
  OutputRecorder recorder_;
  VectorXd f_, f_sample_, work_;
};

// ode45's weighted error (4.21): h max_i |sum_j E_j k_j,i| /
// max(|y_i|, |ynew_i|, AbsTol/RelTol), compared with RelTol.
double weighted_error(const Stages& k, const VectorXd& y, const VectorXd& y_new, double threshold, double h) {
  double largest = 0.0;
  for (Index i = 0; i < y.size(); ++i) {
    double e = 0.0;
    for (int j = 0; j < stages; ++j) e += error_weight[j] * k[j](i);
    largest = std::max(largest, std::abs(e) / std::max({std::abs(y(i)), std::abs(y_new(i)), threshold}));
  }
  return h * largest;
}

// ode45's initial step (4.22) from y'(t0).
double initial_step(const VectorXd& y, const VectorXd& dy, double threshold, double rtol, double hmax,
                    double interval) {
  double absh = std::min(hmax, interval);
  const double rh = (dy.cwiseAbs().array() / y.cwiseAbs().cwiseMax(threshold).array()).maxCoeff() /
                    (0.8 * std::pow(rtol, order_exponent));
  if (absh * rh > 1.0) absh = 1.0 / rh;
  return std::max(absh, 16.0 * spacing(0.0));
}

struct Tolerances {
  double rtol, atol, hmax;
};

Tolerances tolerances(const DormandPrinceOptions& options, double t_final) {
  if (!(options.relative_tolerance > 0.0) || !(options.absolute_tolerance > 0.0))
    throw InputError(scheme + ": relative_tolerance and absolute_tolerance must be positive");
  if (!(options.max_step >= 0.0) || !std::isfinite(options.max_step))
    throw InputError(scheme + ": max_step must be >= 0 (0 = a tenth of the interval)");
  const double rtol = std::max(options.relative_tolerance, 100.0 * std::numeric_limits<double>::epsilon());
  const double max_step = options.max_step > 0.0 ? options.max_step : 0.1 * t_final;
  return {rtol, options.absolute_tolerance, std::min(t_final, max_step)};
}

// Dense output (4.23): the first n entries of y(t + theta h) from the step's stages.
void interpolate(const VectorXd& y, const Stages& k, double h, double theta, Index n, VectorXd& y_theta) {
  y_theta.head(n) = y.head(n);
  for (int j = 0; j < stages; ++j) {
    const auto& b = continuous_extension[j];
    const double weight = theta * (b[0] + theta * (b[1] + theta * (b[2] + theta * b[3])));
    if (weight != 0.0) y_theta.head(n).noalias() += (h * weight) * k[j].head(n);
  }
}

}  // namespace

void first_order_derivative(const SecondOrderSystem& system, ConstVectorRef f, ConstVectorRef y, VectorRef dy,
                            VectorRef work) {
  const Index n = system.size();
  dy.head(n) = y.tail(n);
  auto acceleration = dy.tail(n);
  system.unbalanced_force(f, y.tail(n), y.head(n), acceleration, work);
  system.mass_solve_in_place(acceleration);
}

DormandPrinceRun run_dormand_prince(FirstOrderProblem& problem, VectorXd y0, const OutputGrid& out,
                                    double step, const DormandPrinceOptions& options, log::Stopwatch& clock) {
  // 1. Tolerances, state and work vectors.
  const double t_final = out.end();
  const Tolerances tol = tolerances(options, t_final);
  const double threshold = tol.atol / tol.rtol;
  const Index size = y0.size(), interpolated = problem.interpolated_size();
  VectorXd y = std::move(y0), y_new(size), y_stage(size), y_sample(size);
  Stages k;
  for (auto& stage : k) stage.resize(size);

  // 2. First derivative, first sample and the initial step.
  problem.derivative(0.0, y, k[0]);
  problem.accept(0.0, y);
  problem.sample(0.0, y);
  double absh = step > 0.0 ? std::min(tol.hmax, std::max(16.0 * spacing(0.0), step))
                           : initial_step(y, k[0], threshold, tol.rtol, tol.hmax, out.interval);
  const double first_step = absh;
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  DormandPrinceRun run;
  run.setup_seconds = clock.lap();

  // 3. ode45's main loop (4.24): attempt, accept or shrink, sample, grow.
  double t = 0.0;
  Index next_sample = 1;
  for (bool done = false; !done;) {
    const double hmin = 16.0 * spacing(t);
    absh = std::min(tol.hmax, std::max(hmin, absh));
    double h = absh;
    if (1.1 * absh >= t_final - t) {  // stretch the step to the end if within 10%
      h = absh = t_final - t;
      done = true;
    }
    bool no_failure = true;
    double err = 0.0, t_new = 0.0;
    for (;;) {
      for (int i = 1; i < stages; ++i) {
        const bool last = i == stages - 1;  // the 5th-order solution y_new and f(t_new, y_new)
        VectorXd& target = last ? y_new : y_stage;
        target = y;
        for (int j = 0; j < i; ++j)
          if (coupling[i][j] != 0.0) target.noalias() += (h * coupling[i][j]) * k[j];
        if (last) t_new = done ? t_final : t + h;
        problem.derivative(last ? t_new : t + node[i] * h, target, k[i]);
      }
      h = t_new - t;  // ode45 "purifies" h after hitting t_final
      err = weighted_error(k, y, y_new, threshold, absh);
      if (!std::isfinite(err))
        throw NumericalError(scheme + ": the solution became non-finite at t = " + std::to_string(t));
      if (err <= tol.rtol) break;
      ++run.rejected_steps;
      if (absh <= hmin)
        throw NumericalError(scheme + ": step size fell to the minimum 16 eps(t) = " + std::to_string(hmin) +
                             " s at t = " + std::to_string(t) + " s; the tolerances cannot be met");
      absh = no_failure ? std::max(hmin, absh * std::max(0.1, 0.8 * std::pow(tol.rtol / err, order_exponent)))
                        : std::max(hmin, 0.5 * absh);
      no_failure = false;
      h = absh;
      done = false;
    }
    ++run.steps;
    smallest = std::min(smallest, h);
    largest = std::max(largest, h);
    problem.accept(t_new, y_new);

    // Samples inside (t, t_new] from the continuous extension (4.23).
    for (; next_sample < out.samples && out.time(next_sample) <= t_new; ++next_sample) {
      const double t_sample = out.time(next_sample);
      if (t_sample == t_new) {
        problem.sample(t_sample, y_new);
      } else {
        interpolate(y, k, h, (t_sample - t) / h, interpolated, y_sample);
        problem.sample(t_sample, y_sample);
      }
    }
    if (done) break;
    if (no_failure) {  // growth at most 5x, none right after a failure
      const double shrink = 1.25 * std::pow(err / tol.rtol, order_exponent);
      absh = shrink > 0.2 ? absh / shrink : 5.0 * absh;
    }
    t = t_new;
    y.swap(y_new);
    k[0].swap(k[stages - 1]);  // FSAL: f(t_new, y_new) is the next first stage
  }
  run.stepping_seconds = clock.lap();
  run.diagnostics = {{"scheme", "dormand_prince"},     {"relative_tolerance", tol.rtol},
                     {"absolute_tolerance", tol.atol}, {"max_step", tol.hmax},
                     {"initial_step", first_step},     {"smallest_step", smallest},
                     {"largest_step", largest}};
  return run;
}

IntegrationResult integrate_dormand_prince(const SecondOrderSystem& system, const LoadFunction& load,
                                           const TimeGrid& grid, const DormandPrinceOptions& options,
                                           const InitialState& initial) {
  log::Stopwatch clock;
  const OutputGrid out = output_grid(grid, scheme);
  CountedLoad load_at(load, system.load_count());
  PrescribedLoadProblem problem(system, load_at, out.samples);
  const DormandPrinceRun run = run_dormand_prince(
      problem, initial_state_vector(initial, system.size(), scheme), out, grid.step, options, clock);
  IntegrationResult result =
      problem.recorder().take_result(run.steps, load_at, run.setup_seconds, run.stepping_seconds);
  result.rejected_steps = run.rejected_steps;
  result.diagnostics = run.diagnostics;
  return result;
}

}  // namespace railmodal::solver
