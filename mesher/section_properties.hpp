// Section properties integrated on the 8-node section mesh (3x3 Gauss, isoparametric, so curved outline
// edges count): area, centroid, second moments, the Saint-Venant torsion constant, and from the
// Saint-Venant flexure solution the energy shear coefficients and the shear centre.
//
// Torsion (docs/mesher.md, "Section properties"): the warping function ω(y, z) of uniform torsion solves
//   ∇²ω = 0 in the section,  ∂ω/∂n = z n_y − y n_z on the outline   (y, z from the centroid),
// in weak form ∫ ∇v·∇ω dA = ∫ (z ∂v/∂y − y ∂v/∂z) dA for every v, i.e. K ω = f; then
//   J = ∫ (y² + z² + y ∂ω/∂z − z ∂ω/∂y) dA = I_p − ωᵀ f.
//
// Flexure (docs/mesher.md, "Shear coefficients and shear centre"): for a bending stress varying along x as
// ∂σ_xx/∂x = −E g, g = y or z, the shear strains are γ = ∇χ + h with h the Poisson-effect polynomial,
//   ∇²χ = 2 g in the section,  ∂χ/∂n = −h·n on the outline,
// in weak form ∫ ∇v·∇χ dA = −∫ (∇v·h + 2(1 + ν) v g) dA, on the same K. The shear stresses of a unit
// shear force give κ = V² / (A ∫ τ·τ dA) (equal strain energy) and, through their moment, the shear centre.
#pragma once

#include "mesher/section_mesh.hpp"

namespace railmodal::mesher {

struct SectionProperties {
  double area = 0;                   // m²
  Point2 centroid = Point2::Zero();  // (y_c, z_c), m
  double I_yy = 0;              // ∫ (z − z_c)² dA about the horizontal axis (vertical bending), m⁴
  double I_zz = 0;              // ∫ (y − y_c)² dA about the vertical axis (lateral bending), m⁴
  double I_yz = 0;              // ∫ (y − y_c)(z − z_c) dA, m⁴
  double torsion_constant = 0;  // Saint-Venant J, m⁴
  double poisson = 0;           // ν of the flexure solution below
  double kappa_y = 0;           // shear coefficient of vertical bending (with I_yy; shear force along z)
  double kappa_z = 0;           // shear coefficient of lateral bending (with I_zz; shear force along y)
  Point2 shear_centre = Point2::Zero();  // (y_s, z_s), m: the line of action of the flexural shear stresses
};

// InputError for ν outside (−1, 0.5).
SectionProperties section_properties(const SectionMesh& mesh, double poisson = 0.3);

}  // namespace railmodal::mesher
