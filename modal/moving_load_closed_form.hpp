// Closed-form steady state of an infinite Euler–Bernoulli beam on a
// viscoelastic Winkler foundation under a constant load F moving at speed V
// (Frýba), the reference the 1D moving-element rail is checked against
// (docs/formulation.md §2, eqs. 2.9–2.13). In the moving coordinate ξ (ξ > 0
// ahead of the load):
//
//     EI w'''' + ρA V² w'' − c V w' + k w = F δ(ξ)
//
// solved by residues of its Fourier integral over the four roots κ_j of
// D(κ) = EI κ⁴ − ρA V² κ² − i c V κ + k. Also the railmodal.analytic artifact.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>

#include "modal/beam_element.hpp"

namespace railmodal::io {
class ArtifactWriter;
}

namespace railmodal::modal {

inline constexpr const char* kAnalyticSchema = "railmodal.analytic";
inline constexpr int kAnalyticSchemaVersion = 1;

// v_cr = (4 k EI / (ρA)²)^(1/4): the speed at which an undamped beam's steady state is unbounded (eq. 2.12).
double critical_speed(const BeamProperties& properties);

class MovingLoadSteadyState {
 public:
  // InputError for k = 0 (no foundation: no steady state) or c = 0 with |V| ≥ v_cr.
  MovingLoadSteadyState(const BeamProperties& properties, double speed);

  // w(ξ)/F (m/N), eq. 2.11.
  double compliance(double xi) const;
  // The roots κ_j of D (1/m): two in the upper half-plane (the field ahead of
  // the load, ξ > 0), then two in the lower half-plane (behind it).
  const std::array<std::complex<double>, 4>& wavenumbers() const { return wavenumbers_; }

 private:
  std::array<std::complex<double>, 4> wavenumbers_;
  std::array<std::complex<double>, 4> inverse_slopes_;  // 1/D'(κ_j) (m/N): the residues
};

// w(0) and w(ξ) on a uniform grid of `points` (odd, so ξ = 0 is on it) over [−half_width, half_width].
struct MovingLoadProfile {
  double contact_displacement = 0.0;  // w(0) (m)
  Eigen::VectorXd xi, w;              // m, m
};
MovingLoadProfile moving_load_profile(const MovingLoadSteadyState& steady_state, double force,
                                      double half_width, Eigen::Index points);

// Writes railmodal.analytic (docs/artifacts.md) for the beam `properties` under `force` at `speed`.
void write_moving_load_profile(const MovingLoadProfile& profile, const BeamProperties& properties,
                               double speed, double force, io::ArtifactWriter& writer);

}  // namespace railmodal::modal
