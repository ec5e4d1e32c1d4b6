// Hermite cubic Euler–Bernoulli element for vertical bending of the rail in
// the frame moving with the vehicle (docs/formulation.md §1, §2, eqs. 1.1–2.5).
//
// Element DOFs (w1, θ1, w2, θ2), θ = ∂w/∂x. The element matrices are
// integrals of products of the shape functions N and their x-derivatives,
// computed by Gauss quadrature that is exact for these polynomials.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace railmodal::modal {

using Matrix4d = Eigen::Matrix4d;

// Section and bed of the 1D rail; the defaults are UIC60 on the reference
// study's vertical bed (docs/formulation.md §2; DATA.md §1, §2).
struct BeamProperties {
  double young = 210e9;              // E (Pa)
  double second_moment = 3038.3e-8;  // I about the horizontal axis (m^4)
  double mass_per_length = 60.21;    // ρA (kg/m)
  double bed_stiffness = 43.7e6;     // k per unit rail length (N/m²)
  double bed_damping = 12.6e3;       // c per unit rail length (N s/m²)

  double bending_stiffness() const { return young * second_moment; }
};

// InputError naming `source` and the field for E, I, ρA not positive or k, c negative / not finite.
void validate(const BeamProperties& properties, const std::string& source);

// Keys as the railmodal-assemble options: young, second-moment, mass-per-length, bed-stiffness, bed-damping.
nlohmann::json to_json(const BeamProperties& properties);
// InputError naming `source` and the key when one is missing or not a number.
BeamProperties beam_properties_from_json(const nlohmann::json& parameters, const std::string& source);

// The four shape-function integrals over an element of length h (eq. 1.2):
struct HermiteIntegrals {
  Matrix4d n_n;      // ∫ Nᵀ N dx
  Matrix4d nxx_nxx;  // ∫ N''ᵀ N'' dx
  Matrix4d n_nx;     // ∫ Nᵀ N' dx   (convective; skew up to the end terms)
  Matrix4d nx_nx;    // ∫ N'ᵀ N' dx
};
HermiteIntegrals hermite_integrals(double h);

// Element matrices of eq. (R) (eqs. 2.1–2.5).
struct BeamElementMatrices {
  Matrix4d M, K, G, A, Kw, Cw, Kcw;
};
BeamElementMatrices beam_element_matrices(double h, const BeamProperties& properties);

}  // namespace railmodal::modal
