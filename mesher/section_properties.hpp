// Section properties integrated on the 8-node section mesh (3x3 Gauss, isoparametric, so curved outline
// edges count): area, centroid, second moments and the Saint-Venant torsion constant.
//
// Torsion (docs/mesher.md, "Section properties"): the warping function ω(y, z) of uniform torsion solves
//   ∇²ω = 0 in the section,  ∂ω/∂n = z n_y − y n_z on the outline   (y, z from the centroid),
// in weak form ∫ ∇v·∇ω dA = ∫ (z ∂v/∂y − y ∂v/∂z) dA for every v, i.e. K ω = f; then
//   J = ∫ (y² + z² + y ∂ω/∂z − z ∂ω/∂y) dA = I_p − ωᵀ f.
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
};

SectionProperties section_properties(const SectionMesh& mesh);

}  // namespace railmodal::mesher
