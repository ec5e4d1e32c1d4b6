// The critical speeds of the undamped moving-frame model: the speeds V at which the steady-state stiffness
// K + Kw − V² A is singular, i.e. V² = λ of (K + Kw) x = λ A x (formulation eq. R with the bed damping
// Cw, Kcw left out). Below the lowest one K + Kw − V² A is positive definite, above it indefinite, so the
// count of critical speeds below V is the number of negative pivots of its LDLᵀ (Sylvester's law of
// inertia; MUMPS, modal/shifted_pencil.hpp).
//
// Why the inertia and not the closed form v_cr = (4 k E I / (ρA)²)^¼ (moving_load_closed_form.hpp): that
// is the infinite Euler–Bernoulli beam's; a finite cyclic FE model has only the wavenumbers 2πn/L, whose
// lowest critical speed lies above it, and a 3D rail has none in closed form. Why not the sign of det K_eq
// from railmodal-static's LU: on a cyclic rail the eigenvalues cross zero in pairs (the cos/sin pair of
// every wavenumber), so the sign never changes, and the bed damping's V Kcw keeps K_eq regular above the
// critical speed anyway.
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "modal/fe_model.hpp"

namespace railmodal::modal {

struct CriticalSpeedCheck {
  double speed = 0.0;                 // V
  std::optional<Eigen::Index> below;  // critical speeds below V (counted with multiplicity); nullopt:
                                      // undetermined (K + Kw − V²A singular, e.g. a free rail)
  double lowest_low = 0.0,
         lowest_high = 0.0;  // when below > 0: the lowest critical speed lies in [low, high]
  bool supercritical() const { return below && *below > 0; }
};

// One LDLᵀ of K + Kw − V²A; when V is above the lowest critical speed, bisection on V with more of them
// brackets that speed to `relative_width` (7 more factorisations for 1 %).
CriticalSpeedCheck check_critical_speed(const FeModel& fe, double speed, double relative_width = 0.01);

}  // namespace railmodal::modal
