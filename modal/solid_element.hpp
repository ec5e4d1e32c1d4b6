// The 20-node serendipity hexahedron of the 3D rail (docs/formulation.md §1, eqs. 1.5–1.8) and the 8-node
// quadrilateral face of its Winkler bed (§2, eq. 2.14). Shape functions in gmsh node order (types 17 and
// 16) come from the mesher (mesher/rail_mesh_element.hpp, mesher/section_element.hpp); integration by
// 3x3x3 (3x3 on faces) Gauss points, exact for the mass-type integrands of an affine element.
//
// DOF ordering: node a of an element carries the element DOFs 3a + i, i = 0, 1, 2 for the displacement
// components u_x, u_y, u_z (the global DOFs of mesh node n are 3n + i likewise).
//
// M, G, A and the bed matrices act on each displacement component alike: they are stored as their scalar
// node-by-node integrals (20x20 or 8x8) and expanded to DOFs by the Kronecker product with I₃ (a diagonal
// matrix of bed coefficients for the bed), eqs. 1.7 and 2.14.
#pragma once

#include <Eigen/Dense>
#include <string>

namespace railmodal::modal {

using Matrix20d = Eigen::Matrix<double, 20, 20>;
using Matrix60d = Eigen::Matrix<double, 60, 60>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;
using HexCoordinates = Eigen::Matrix<double, 20, 3>;
using FaceCoordinates = Eigen::Matrix<double, 8, 3>;

// Linear isotropic elastic material (defaults: rail steel, DATA.md).
struct SolidMaterial {
  double young = 210e9;   // E (Pa)
  double poisson = 0.3;   // ν
  double density = 7850;  // ρ (kg/m³)
};

// InputError naming `source` and the field for E, ρ not positive or ν outside (−1, ½).
void validate(const SolidMaterial& material, const std::string& source);

// Scalar integrals of one hexahedron (eq. 1.7) and its stiffness (eq. 1.6).
struct SolidElementMatrices {
  Matrix20d n_n;    // ∫ N Nᵀ dV
  Matrix20d n_nx;   // ∫ N (∂N/∂x)ᵀ dV   (convective, §2)
  Matrix20d nx_nx;  // ∫ ∂N/∂x (∂N/∂x)ᵀ dV
  Matrix60d K;      // ∫ Bᵀ D B dV
  double volume = 0;
};

// Element matrices of the hexahedron with nodes x (gmsh order, x unwrapped across a cyclic seam).
// NumericalError naming `element` (the mesh's element index) if det J ≤ 0 at a Gauss point.
SolidElementMatrices solid_element_matrices(const HexCoordinates& x, const SolidMaterial& material,
                                            long element);

// s ⊗ I₃ scaled: the 60x60 DOF matrix of a scalar 20x20 integral (ρ s ⊗ I₃ is M, G or A, eq. 1.7).
Matrix60d expand_to_dofs(const Matrix20d& scalar, double factor);

// Scalar integrals over one 8-node face (eq. 2.14); ∂N/∂x is the face's own tangential derivative.
struct FaceIntegrals {
  Matrix8d n_n;   // ∫ N Nᵀ dΓ
  Matrix8d n_nx;  // ∫ N (∂N/∂x)ᵀ dΓ
  double area = 0;
};

// NumericalError naming `face` if the face is degenerate at a Gauss point or x is not tangential to it.
FaceIntegrals face_integrals(const FaceCoordinates& x, long face);

}  // namespace railmodal::modal
