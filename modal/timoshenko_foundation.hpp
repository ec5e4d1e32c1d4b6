// Closed-form dispersion of a Timoshenko beam on a Winkler (elastic) foundation, the reference for the
// bending pairs of the cyclic 3D rail on its bed (docs/formulation.md §2.15). For the wave
// w = W cos kx, ψ = Ψ sin kx of
//   ρA ẅ = κGA (w'' − ψ') − k_f w,   ρI ψ̈ = EI ψ'' + κGA (w' − ψ),
// det(K(k) − ω² M) = 0 with
//   K = [κGA k² + k_f, κGA k; κGA k, EI k² + κGA],   M = diag(ρA, ρI)
// has two roots ω² per wavenumber: the bending branch (lower) and the shear branch (upper).
#pragma once

namespace railmodal::modal {

struct TimoshenkoOnFoundation {
  double young = 210e9;             // E (Pa)
  double poisson = 0.3;             // ν: G = E / (2(1 + ν))
  double density = 7850;            // ρ (kg/m³)
  double area = 0;                  // A (m²)
  double second_moment = 0;         // I of the bending plane (m⁴)
  double shear_coefficient = 0;     // κ
  double foundation_stiffness = 0;  // k_f per unit length (N/m²)
};

// InputError naming the field for E, ρ, A, I, κ not positive, ν outside (−1, ½) or k_f negative.
void validate(const TimoshenkoOnFoundation& beam);

struct TimoshenkoBranches {
  double bending = 0;  // ω (rad/s), the lower root
  double shear = 0;    // ω (rad/s), the upper root
};

// The two frequencies of the wave of wavenumber k (1/m).
TimoshenkoBranches timoshenko_branches(const TimoshenkoOnFoundation& beam, double wavenumber);

}  // namespace railmodal::modal
