// What the three integrators share (docs/integrators.md §4.7): the output
// grid, counted load evaluations, the initial state, output recording and
// timing. Internal to railmodal_solver.
#pragma once

#include <string>

#include "solver/integrators.hpp"

namespace railmodal::solver {

// Samples t_i = i * interval, i = 0 .. samples - 1 (4.25).
struct OutputGrid {
  Index samples = 0;
  double interval = 0.0;
  double time(Index i) const { return static_cast<double>(i) * interval; }
  double end() const { return time(samples - 1); }
};

// Throws InputError naming `scheme` for a non-positive or non-finite
// t_end / output_interval, or t_end < output_interval.
OutputGrid output_grid(const TimeGrid& grid, const std::string& scheme);

// Fixed-step schemes: k with output_interval = k * step within 1e-9
// relative; InputError otherwise.
Index steps_per_output(const TimeGrid& grid, const std::string& scheme);

// [q0; v0] (2n), zero where the initial state is empty; InputError on a size
// mismatch.
VectorXd initial_state_vector(const InitialState& initial, Index size, const std::string& scheme);

// The caller's load, counted, with its size checked after every call.
class CountedLoad {
 public:
  CountedLoad(const LoadFunction& load, Index size) : load_(load), size_(size) {}
  void operator()(double t, VectorXd& f);
  long evaluations() const { return evaluations_; }

 private:
  const LoadFunction& load_;
  Index size_;
  long evaluations_ = 0;
};

// Fills IntegrationResult::time / outputs: y = (model part) + R f (4.1).
class OutputRecorder {
 public:
  OutputRecorder(const SecondOrderSystem& system, Index samples);

  // `write_model_output(column)` writes the model part (Y q) into the
  // sample's column; the static correction R f is added here.
  template <typename WriteModelOutput>
  void record(double t, const VectorXd& f, WriteModelOutput&& write_model_output) {
    auto column = result_.outputs.col(next_);
    write_model_output(column);
    if (static_correction_.size() != 0) column.noalias() += static_correction_ * f;
    result_.time(next_++) = t;
  }
  // The result, with the counters and timings filled in.
  IntegrationResult take_result(long steps, const CountedLoad& load, double setup_seconds,
                                double stepping_seconds);

 private:
  const MatrixXd& static_correction_;
  IntegrationResult result_;
  Index next_ = 0;
};

// The counters and timings of a finished integration (4.25).
void set_counters(IntegrationResult& result, long steps, long load_evaluations, double setup_seconds,
                  double stepping_seconds);

}  // namespace railmodal::solver
