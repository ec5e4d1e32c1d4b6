#include "solver/integration_support.hpp"

#include <cmath>

#include "common/error.hpp"

namespace railmodal::solver {
namespace {

constexpr double grid_tolerance = 1e-9;  // relative slack on grid ratios (4.25)

std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g s", t);
  return text;
}

void require_positive(double value, const std::string& field, const std::string& scheme) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(scheme + ": time grid " + field + " must be positive and finite (got " + seconds(value) +
                     ")");
}

}  // namespace

OutputGrid output_grid(const TimeGrid& grid, const std::string& scheme) {
  require_positive(grid.t_end, "t_end", scheme);
  require_positive(grid.output_interval, "output_interval", scheme);
  const double intervals = std::floor(grid.t_end / grid.output_interval + grid_tolerance);
  if (intervals < 1.0)
    throw InputError(scheme + ": time grid t_end (" + seconds(grid.t_end) +
                     ") is shorter than output_interval (" + seconds(grid.output_interval) + ")");
  return {static_cast<Index>(intervals) + 1, grid.output_interval};
}

Index steps_per_output(const TimeGrid& grid, const std::string& scheme) {
  require_positive(grid.step, "step", scheme);
  const double ratio = grid.output_interval / grid.step;
  const double k = std::round(ratio);
  if (k < 1.0 || std::abs(ratio - k) > grid_tolerance * ratio)
    throw InputError(scheme + ": time grid output_interval (" + seconds(grid.output_interval) +
                     ") is not an integer multiple of step (" + seconds(grid.step) + ")");
  return static_cast<Index>(k);
}

VectorXd initial_state_vector(const InitialState& initial, Index size, const std::string& scheme) {
  VectorXd x = VectorXd::Zero(2 * size);
  const auto take = [&](const VectorXd& part, Index offset, const std::string& field) {
    if (part.size() == 0) return;
    if (part.size() != size)
      throw InputError(scheme + ": initial " + field + " has " + std::to_string(part.size()) +
                       " entries, the system has " + std::to_string(size) + " degrees of freedom");
    x.segment(offset, size) = part;
  };
  take(initial.displacement, 0, "displacement");
  take(initial.velocity, size, "velocity");
  return x;
}

void CountedLoad::operator()(double t, VectorXd& f) {
  load_(t, f);
  ++evaluations_;
  if (f.size() != size_)
    throw InputError("load function returned " + std::to_string(f.size()) + " forces at t = " + seconds(t) +
                     ", the system has " + std::to_string(size_) + " loaded degrees of freedom");
}

OutputRecorder::OutputRecorder(const SecondOrderSystem& system, Index samples)
    : static_correction_(system.static_correction()) {
  result_.time.resize(samples);
  result_.outputs.resize(system.output_count(), samples);
}

IntegrationResult OutputRecorder::take_result(long steps, const CountedLoad& load, double setup_seconds,
                                              double stepping_seconds) {
  set_counters(result_, steps, load.evaluations(), setup_seconds, stepping_seconds);
  return std::move(result_);
}

void set_counters(IntegrationResult& result, long steps, long load_evaluations, double setup_seconds,
                  double stepping_seconds) {
  result.steps = steps;
  result.load_evaluations = load_evaluations;
  result.setup_seconds = setup_seconds;
  result.stepping_seconds = stepping_seconds;
}

}  // namespace railmodal::solver
