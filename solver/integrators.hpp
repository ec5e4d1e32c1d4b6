// Time integrators for SecondOrderSystem (formulation §4; as implemented:
// docs/integrators.md):
//  - decoupled exponential scheme on the state-space eigenbasis (ZOH / FOH),
//    with left eigenvectors (default) or the study's pseudoinverse variant;
//  - Newmark average acceleration (beta = 1/4, gamma = 1/2), effective matrix
//    factorised once;
//  - adaptive Dormand-Prince 5(4) with ode45's controls and dense output.
// All start from rest unless an initial state is given, and sample the
// outputs y = Y q + R f at t_i = i dt_out, i = 0 .. floor(t_end / dt_out)
// (the last sample is the end of the integration), (4.25).
// Bad grids or initial states throw InputError; numerical failures
// (defective spectrum that cannot be handled, step size underflow)
// NumericalError.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "solver/second_order_system.hpp"

namespace railmodal::solver {

struct TimeGrid {
  double t_end = 0.0;            // simulated time (s)
  double step = 0.0;             // fixed step (s); initial-step hint for adaptive (0 = automatic)
  double output_interval = 0.0;  // sampling of the outputs (s); a multiple of `step` for fixed-step schemes
};

struct InitialState {
  VectorXd displacement;  // empty = zero
  VectorXd velocity;      // empty = zero
};

struct IntegrationResult {
  VectorXd time;            // sample times (s)
  MatrixXd outputs;         // ny x samples
  long steps = 0;           // accepted steps
  long rejected_steps = 0;  // adaptive schemes only
  long load_evaluations = 0;
  double setup_seconds = 0.0;     // factorisations, eigen-decomposition, precomputation
  double stepping_seconds = 0.0;  // the time loop alone
  nlohmann::json diagnostics;     // scheme-specific report; keys in docs/integrators.md §4.4-§4.6
};

enum class LoadHold { zero_order, first_order };
enum class ProjectionInverse { left_eigenvectors, pseudoinverse };

struct DecoupledOptions {
  LoadHold hold = LoadHold::first_order;
  ProjectionInverse inverse = ProjectionInverse::left_eigenvectors;
  // Eigenvalues whose condition number (4.10) exceeds this (defective or
  // nearly so: critically damped pairs, rigid-body and spin modes) are
  // integrated as one small real invariant block with its exact matrix
  // exponential (4.11)-(4.12).
  double max_eigenvalue_condition = 1e6;
  // Eigenvalues closer than this times the spectral radius are biorthonormalised
  // together as one cluster (4.4).
  double cluster_tolerance = 1e-8;
  // Largest exact block; beyond it the integrator gives up (NumericalError).
  Eigen::Index max_exact_block_size = 64;
};

struct DormandPrinceOptions {
  double relative_tolerance = 1e-3;  // ode45 default RelTol
  double absolute_tolerance = 1e-6;  // ode45 default AbsTol
  double max_step = 0.0;             // 0 = ode45 default: |t_end - t0| / 10
};
// The initial step is TimeGrid::step if positive, else ode45's rule (4.22).

IntegrationResult integrate_decoupled(const SecondOrderSystem& system, const LoadFunction& load,
                                      const TimeGrid& grid, const DecoupledOptions& options,
                                      const InitialState& initial = {});
IntegrationResult integrate_newmark(const SecondOrderSystem& system, const LoadFunction& load,
                                    const TimeGrid& grid, const InitialState& initial = {});
IntegrationResult integrate_dormand_prince(const SecondOrderSystem& system, const LoadFunction& load,
                                           const TimeGrid& grid, const DormandPrinceOptions& options,
                                           const InitialState& initial = {});

// ||u - u_ref||_2 / ||u_ref||_2 over a time series (4.26). Throws InputError
// if the sizes differ or u_ref is zero.
double discrepancy(const VectorXd& u, const VectorXd& u_ref);

}  // namespace railmodal::solver
