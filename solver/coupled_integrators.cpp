// Coupled bodies under a state-dependent load: decoupled ZOH/FOH, Newmark, Dormand-Prince
// (coupled_integrators.hpp; docs/integrators.md §4.8).
#include "solver/coupled_integrators.hpp"

#include <string>

#include "common/error.hpp"
#include "common/log.hpp"
#include "solver/decoupled_stepper.hpp"
#include "solver/dormand_prince_core.hpp"

namespace railmodal::solver {
namespace {

const std::string decoupled_scheme = "coupled decoupled integrator";
const std::string newmark_scheme = "coupled Newmark integrator";
const std::string dormand_prince_scheme = "coupled Dormand-Prince integrator";

// The caller's load, counted, its forces checked after every solve (4.44).
class CountedStepLoad {
 public:
  CountedStepLoad(StepLoad& load, Index size) : load_(load), size_(size) {}
  void solve(double t, const VectorXd& free_outputs, const MatrixXd& feedthrough, VectorXd& forces) {
    load_.solve(t, free_outputs, feedthrough, forces);
    ++solves_;
    if (forces.size() != size_)
      throw InputError(log::cat("coupled load returned ", forces.size(), " forces at t = ", t,
                                " s, the bodies have ", size_, " loads"));
    if (!forces.allFinite())
      throw NumericalError(log::cat("coupled load: a non-finite force at t = ", t, " s"));
  }
  void accept(double t, const VectorXd& forces) { load_.accept(t, forces); }
  long solves() const { return solves_; }

 private:
  StepLoad& load_;
  Index size_;
  long solves_ = 0;
};

// The samples: stacked outputs y = y_free + D f and forces f.
class CoupledRecorder {
 public:
  CoupledRecorder(const CoupledBodies& bodies, Index samples) {
    result_.time.resize(samples);
    result_.outputs.resize(bodies.output_size(), samples);
    result_.forces.resize(bodies.load_size(), samples);
  }
  void record(double t, const VectorXd& free_outputs, const MatrixXd& feedthrough, const VectorXd& forces) {
    auto column = result_.outputs.col(next_);
    column = free_outputs;
    column.noalias() += feedthrough * forces;
    result_.forces.col(next_) = forces;
    result_.time(next_++) = t;
  }
  CoupledResult take_result(long steps, const CountedStepLoad& load, double setup_seconds,
                            double stepping_seconds) {
    set_counters(result_, steps, load.solves(), setup_seconds, stepping_seconds);
    return std::move(result_);
  }

 private:
  CoupledResult result_;
  Index next_ = 0;
};

// [q0; v0] of every body; InputError for a count or size mismatch.
std::vector<VectorXd> initial_states(const CoupledBodies& bodies, const InitialStates& initial,
                                     const std::string& scheme) {
  if (!initial.empty() && static_cast<Index>(initial.size()) != bodies.count())
    throw InputError(
        log::cat(scheme, ": ", initial.size(), " initial states for ", bodies.count(), " bodies"));
  std::vector<VectorXd> states;
  for (Index b = 0; b < bodies.count(); ++b)
    states.push_back(initial_state_vector(initial.empty() ? InitialState{} : initial[b],
                                          bodies.body(b).size(), log::cat(scheme, " (body ", b, ")")));
  return states;
}

// Body b's displacement and velocity rows of the stacked outputs.
auto displacement_rows(VectorXd& outputs, const CoupledBodies& bodies, Index b) {
  return outputs.segment(bodies.output_offset(b), bodies.body(b).output_count());
}
auto velocity_rows(VectorXd& outputs, const CoupledBodies& bodies, Index b) {
  return outputs.segment(bodies.velocity_offset(b), bodies.body(b).output_count());
}
auto loads_of(const VectorXd& forces, const CoupledBodies& bodies, Index b) {
  return forces.segment(bodies.load_offset(b), bodies.body(b).load_count());
}
// Body b's block of a stacked feedthrough: rows `row` (0 displacement, ny velocity) onwards.
auto feedthrough_block(MatrixXd& d, const CoupledBodies& bodies, Index b, Index row) {
  const SecondOrderSystem& s = bodies.body(b);
  return d.block(bodies.output_offset(b) + row, bodies.load_offset(b), s.output_count(), s.load_count());
}

}  // namespace

CoupledBases::CoupledBases(const CoupledBodies& bodies, const DecoupledOptions& options) {
  log::Stopwatch clock;
  parts_ = bodies.linear_parts();
  for (const SecondOrderSystem* part : parts_) bases_.push_back(decoupled_basis(*part, options));
  seconds_ = clock.lap();
}

const StateSpaceBasis& CoupledBases::of(const SecondOrderSystem& body) const {
  for (size_t p = 0; p < parts_.size(); ++p)
    if (parts_[p] == &body.linear_part()) return bases_[p];
  throw InputError(decoupled_scheme +
                   ": the bases were built for other bodies (no basis of this body's linear part)");
}

nlohmann::json CoupledBases::diagnostics() const {
  nlohmann::json report = {{"state_space_bases", count()}, {"seconds", seconds_}};
  report["bases"] = nlohmann::json::array();
  for (const StateSpaceBasis& basis : bases_) report["bases"].push_back(basis.diagnostics());
  return report;
}

// Per step (4.46)-(4.50): every body without the end load, the load at t + h through y = y_free + D f,
// then the end load's share. ZOH: D is the static part alone.
CoupledResult integrate_coupled_decoupled(const CoupledBodies& bodies, const CoupledBases& bases,
                                          StepLoad& load, const TimeGrid& grid, LoadHold hold,
                                          const InitialStates& initial) {
  log::Stopwatch clock;
  // 1. Grid, initial states, one stepper per body on its (shared) basis, the feedthroughs (4.47).
  const OutputGrid out = output_grid(grid, decoupled_scheme);
  const Index k_out = steps_per_output(grid, decoupled_scheme);
  const std::vector<VectorXd> x0 = initial_states(bodies, initial, decoupled_scheme);
  const MatrixXd static_feedthrough = bodies.static_feedthrough();
  MatrixXd feedthrough = static_feedthrough;
  std::vector<DecoupledStepper> steppers;
  steppers.reserve(bodies.count());
  for (Index b = 0; b < bodies.count(); ++b) {
    const StateSpaceBasis& basis = bases.of(bodies.body(b));
    DecoupledStepper& stepper = steppers.emplace_back(basis, bodies.body(b), grid.step, hold);
    stepper.start(basis, x0[b]);
    feedthrough_block(feedthrough, bodies, b, 0) += stepper.end_load_feedthrough();
    feedthrough_block(feedthrough, bodies, b, bodies.body(b).output_count()) =
        stepper.end_load_velocity_feedthrough();
  }

  // 2. The load at t = 0 with the static feedthrough, the first sample.
  CountedStepLoad load_at(load, bodies.load_size());
  CoupledRecorder recorder(bodies, out.samples);
  VectorXd free_outputs(bodies.output_size()), f_now = VectorXd::Zero(bodies.load_size()), f_next(f_now);
  const auto write_free_outputs = [&]() {
    for (Index b = 0; b < bodies.count(); ++b) {
      auto y = displacement_rows(free_outputs, bodies, b);
      steppers[b].write_output(y);
      auto z = velocity_rows(free_outputs, bodies, b);
      steppers[b].write_velocity(z);
    }
  };
  write_free_outputs();
  load_at.solve(0.0, free_outputs, static_feedthrough, f_now);
  load_at.accept(0.0, f_now);
  recorder.record(0.0, free_outputs, static_feedthrough, f_now);
  const double setup_seconds = clock.lap();

  // 3. Stepping.
  const Index steps = (out.samples - 1) * k_out;
  for (Index j = 1; j <= steps; ++j) {
    const double t = static_cast<double>(j) * grid.step;
    for (Index b = 0; b < bodies.count(); ++b)
      steppers[b].advance_without_end_load(loads_of(f_now, bodies, b));
    write_free_outputs();
    f_next = f_now;
    load_at.solve(t, free_outputs, feedthrough, f_next);
    for (Index b = 0; b < bodies.count(); ++b) steppers[b].add_end_load(loads_of(f_next, bodies, b));
    load_at.accept(t, f_next);
    f_now.swap(f_next);
    if (j % k_out == 0) recorder.record(t, free_outputs, feedthrough, f_now);
  }

  CoupledResult result = recorder.take_result(steps, load_at, setup_seconds, clock.lap());
  result.diagnostics = bases.diagnostics();
  result.diagnostics["scheme"] = "coupled_decoupled";
  result.diagnostics["hold"] = hold == LoadHold::zero_order ? "zero_order" : "first_order";
  result.diagnostics["step"] = grid.step;
  return result;
}

CoupledResult integrate_coupled_decoupled(const CoupledBodies& bodies, StepLoad& load, const TimeGrid& grid,
                                          const DecoupledOptions& options, const InitialStates& initial) {
  output_grid(grid, decoupled_scheme);  // bad grids fail before the eigen-decompositions
  steps_per_output(grid, decoupled_scheme);
  const CoupledBases bases(bodies, options);
  CoupledResult result = integrate_coupled_decoupled(bodies, bases, load, grid, options.hold, initial);
  result.setup_seconds += bases.seconds();
  return result;
}

namespace {

// Newmark's effective matrices of one linear part for the loads of all its bodies (4.53): one response
// H = S^-1 [C K] per uncoupled block, and S^-1 B for B the bodies' load matrices side by side.
struct NewmarkPart {
  std::unique_ptr<EffectiveResponse> response;
  MatrixXd load_response;  // S^-1 [B_b1 B_b2 ...]
  VectorXd no_load;        // zeros: the response without load, a_free = -H [v*; q*]
};

// One body's state at a time level and the work vectors (4.52).
struct NewmarkBody {
  explicit NewmarkBody(Index n) : q(n), v(n), a(n), work(n) {}
  VectorXd q, v, a, work;
  const NewmarkPart* part = nullptr;
  Index load_column = 0;  // its columns in part->load_response
};

std::vector<NewmarkPart> newmark_parts(const CoupledBodies& bodies, double h,
                                       std::vector<NewmarkBody>& state) {
  std::vector<NewmarkPart> parts(bodies.linear_parts().size());
  for (size_t p = 0; p < parts.size(); ++p) {
    const SecondOrderSystem& linear = *bodies.linear_parts()[p];
    MatrixXd loads(linear.size(), 0);
    for (Index b = 0; b < bodies.count(); ++b) {
      if (bodies.linear_part_of(b) != static_cast<Index>(p)) continue;
      state[b].load_column = loads.cols();
      loads.conservativeResize(Eigen::NoChange, loads.cols() + bodies.body(b).load_count());
      loads.rightCols(bodies.body(b).load_count()) = bodies.body(b).load();
    }
    NewmarkPart& part = parts[p];
    part.response = linear.effective_response(1.0, 0.5 * h, 0.25 * h * h, loads);
    part.no_load = VectorXd::Zero(loads.cols());
    part.load_response.resize(linear.size(), loads.cols());
    const VectorXd rest = VectorXd::Zero(linear.size());
    VectorXd unit = part.no_load;
    for (Index j = 0; j < loads.cols(); ++j) {
      unit(j) = 1.0;
      part.response->solve(unit, rest, rest, part.load_response.col(j));
      unit(j) = 0.0;
    }
  }
  return parts;
}

}  // namespace

// Per step (4.52)-(4.57): predictors, the response without the end load a_free, the load through
// y = y_free + D f, then a = a_free + S^-1 B f and the correctors.
CoupledResult integrate_coupled_newmark(const CoupledBodies& bodies, StepLoad& load, const TimeGrid& grid,
                                        const InitialStates& initial) {
  log::Stopwatch clock;
  // 1. Grid, states, effective matrices per linear part (4.53) and the feedthrough (4.55).
  const OutputGrid out = output_grid(grid, newmark_scheme);
  const Index k_out = steps_per_output(grid, newmark_scheme);
  const double h = grid.step, h2 = 0.25 * h * h;
  const std::vector<VectorXd> x0 = initial_states(bodies, initial, newmark_scheme);
  std::vector<NewmarkBody> state;
  for (Index b = 0; b < bodies.count(); ++b) state.emplace_back(bodies.body(b).size());
  const std::vector<NewmarkPart> parts = newmark_parts(bodies, h, state);
  const MatrixXd static_feedthrough = bodies.static_feedthrough();
  MatrixXd feedthrough = static_feedthrough;
  std::vector<MatrixXd> load_response(bodies.count());  // S^-1 B_b
  for (Index b = 0; b < bodies.count(); ++b) {
    const SecondOrderSystem& body = bodies.body(b);
    NewmarkBody& s = state[b];
    s.part = &parts[bodies.linear_part_of(b)];
    load_response[b] = s.part->load_response.middleCols(s.load_column, body.load_count());
    const MatrixXd output_response = body.output_rows() * load_response[b];
    feedthrough_block(feedthrough, bodies, b, 0) += h2 * output_response;
    feedthrough_block(feedthrough, bodies, b, body.output_count()) = 0.5 * h * output_response;
    s.q = x0[b].head(body.size());
    s.v = x0[b].tail(body.size());
  }

  // 2. The load at t = 0 (static feedthrough) and the consistent accelerations M a0 = B f0 - C v0 - K q0.
  CountedStepLoad load_at(load, bodies.load_size());
  CoupledRecorder recorder(bodies, out.samples);
  VectorXd free_outputs(bodies.output_size()), f = VectorXd::Zero(bodies.load_size());
  for (Index b = 0; b < bodies.count(); ++b) {
    displacement_rows(free_outputs, bodies, b).noalias() = bodies.body(b).output_rows() * state[b].q;
    velocity_rows(free_outputs, bodies, b).noalias() = bodies.body(b).output_rows() * state[b].v;
  }
  load_at.solve(0.0, free_outputs, static_feedthrough, f);
  load_at.accept(0.0, f);
  for (Index b = 0; b < bodies.count(); ++b) {
    NewmarkBody& s = state[b];
    bodies.body(b).unbalanced_force(loads_of(f, bodies, b), s.v, s.q, s.a, s.work);
    bodies.body(b).mass_solve_in_place(s.a);
  }
  recorder.record(0.0, free_outputs, static_feedthrough, f);
  const double setup_seconds = clock.lap();

  // 3. Stepping.
  const Index steps = (out.samples - 1) * k_out;
  for (Index j = 1; j <= steps; ++j) {
    const double t = static_cast<double>(j) * h;
    for (Index b = 0; b < bodies.count(); ++b) {  // predictors and the free response (4.54)
      NewmarkBody& s = state[b];
      const MatrixXd& y = bodies.body(b).output_rows();
      s.q += h * s.v + h2 * s.a;
      s.v += (0.5 * h) * s.a;
      s.part->response->solve(s.part->no_load, s.v, s.q, s.a);
      s.work = s.q + h2 * s.a;
      displacement_rows(free_outputs, bodies, b).noalias() = y * s.work;
      s.work = s.v + (0.5 * h) * s.a;
      velocity_rows(free_outputs, bodies, b).noalias() = y * s.work;
    }
    load_at.solve(t, free_outputs, feedthrough, f);
    for (Index b = 0; b < bodies.count(); ++b) {  // the end load and the correctors (4.56)
      NewmarkBody& s = state[b];
      s.a.noalias() += load_response[b] * loads_of(f, bodies, b);
      s.q += h2 * s.a;
      s.v += (0.5 * h) * s.a;
    }
    load_at.accept(t, f);
    if (j % k_out == 0) recorder.record(t, free_outputs, feedthrough, f);
  }

  CoupledResult result = recorder.take_result(steps, load_at, setup_seconds, clock.lap());
  result.diagnostics = {{"scheme", "coupled_newmark"},
                        {"beta", 0.25},
                        {"gamma", 0.5},
                        {"step", h},
                        {"effective_matrix_sets", parts.size()}};
  return result;
}

namespace {

// The bodies' states side by side, y = [q_1; v_1; q_2; v_2; ...], for Dormand-Prince (4.60): at every
// stage the outputs from the state, the load with the static feedthrough, then each body's acceleration.
class CoupledFirstOrderForm final : public FirstOrderProblem {
 public:
  CoupledFirstOrderForm(const CoupledBodies& bodies, CountedStepLoad& load, Index samples)
      : bodies_(bodies),
        load_(load),
        recorder_(bodies, samples),
        static_feedthrough_(bodies.static_feedthrough()),
        free_outputs_(bodies.output_size()),
        f_(VectorXd::Zero(bodies.load_size())),
        f_sample_(f_) {
    Index offset = 0, largest = 0;
    for (Index b = 0; b < bodies.count(); ++b) {
      state_offsets_.push_back(offset);
      offset += 2 * bodies.body(b).size();
      largest = std::max(largest, bodies.body(b).size());
    }
    state_size_ = offset;
    work_.resize(largest);
  }

  Index state_size() const { return state_size_; }
  VectorXd stacked(const std::vector<VectorXd>& states) const {
    VectorXd y(state_size_);
    for (Index b = 0; b < bodies_.count(); ++b) y.segment(state_offsets_[b], states[b].size()) = states[b];
    return y;
  }

  void derivative(double t, const VectorXd& y, VectorXd& dy) override {
    solve_load(t, y, f_);
    for (Index b = 0; b < bodies_.count(); ++b) {
      const Index n = bodies_.body(b).size(), at = state_offsets_[b];
      first_order_derivative(bodies_.body(b), loads_of(f_, bodies_, b), y.segment(at, 2 * n),
                             dy.segment(at, 2 * n), work_.head(n));
    }
  }
  void sample(double t, const VectorXd& y) override {
    f_sample_ = f_;
    solve_load(t, y, f_sample_);
    recorder_.record(t, free_outputs_, static_feedthrough_, f_sample_);
  }
  Index interpolated_size() const override { return state_size_; }  // the velocity outputs need v
  void accept(double t, const VectorXd&) override { load_.accept(t, f_); }
  CoupledRecorder& recorder() { return recorder_; }

 private:
  // y = Y q + R f, z = Y v (4.61): the load with the static feedthrough.
  void solve_load(double t, const VectorXd& y, VectorXd& f) {
    for (Index b = 0; b < bodies_.count(); ++b) {
      const SecondOrderSystem& body = bodies_.body(b);
      const Index n = body.size(), at = state_offsets_[b];
      displacement_rows(free_outputs_, bodies_, b).noalias() = body.output_rows() * y.segment(at, n);
      velocity_rows(free_outputs_, bodies_, b).noalias() = body.output_rows() * y.segment(at + n, n);
    }
    load_.solve(t, free_outputs_, static_feedthrough_, f);
  }

  const CoupledBodies& bodies_;
  CountedStepLoad& load_;
  CoupledRecorder recorder_;
  MatrixXd static_feedthrough_;
  VectorXd free_outputs_, f_, f_sample_, work_;
  std::vector<Index> state_offsets_;
  Index state_size_ = 0;
};

}  // namespace

CoupledResult integrate_coupled_dormand_prince(const CoupledBodies& bodies, StepLoad& load,
                                               const TimeGrid& grid, const DormandPrinceOptions& options,
                                               const InitialStates& initial) {
  log::Stopwatch clock;
  const OutputGrid out = output_grid(grid, dormand_prince_scheme);
  CountedStepLoad load_at(load, bodies.load_size());
  CoupledFirstOrderForm problem(bodies, load_at, out.samples);
  VectorXd y0 = problem.stacked(initial_states(bodies, initial, dormand_prince_scheme));
  const DormandPrinceRun run = run_dormand_prince(problem, std::move(y0), out, grid.step, options, clock);
  CoupledResult result =
      problem.recorder().take_result(run.steps, load_at, run.setup_seconds, run.stepping_seconds);
  result.rejected_steps = run.rejected_steps;
  result.diagnostics = run.diagnostics;
  result.diagnostics["scheme"] = "coupled_dormand_prince";
  return result;
}

}  // namespace railmodal::solver
