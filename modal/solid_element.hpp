// The 20-node serendipity hexahedron of the 3D rail and wheelset and the wheelset's 15-node wedge
// (docs/formulation.md §1, eqs. 1.5–1.8, §3, eqs. 3.8–3.12) and the 8-node quadrilateral faces of the rail's
// Winkler bed (§2, eq. 2.14) and of the wheelset's journals (eq. 3.14). Shape functions in gmsh node order
// (types 17 and 16) come from the mesher (mesher/rail_mesh_element.hpp, mesher/section_element.hpp);
// integration by 3x3x3 (3x3 on faces) Gauss points, exact for the mass-type integrands of an affine element.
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

// The direction d(x) of the convective derivative d·∇ (eqs. 2.1, 3.10): the mesh moves through the material
// at V d, so the material's velocity in the mesh frame is −V d. The rail's mesh travels with the vehicle:
// d = e_x. The wheelset's spatial mesh sees the material spin about the axle (e_y) at Ω = V/r0:
// d = (u × e_y)/r0 = (−z, 0, x)/r0, which is e_x at the contact points (0, ±y_t, −r0).
struct ConvectionDirection {
  double spin_radius = 0.0;  // r0 > 0: the wheelset's field; 0: the rail's e_x
  Eigen::Vector3d at(const Eigen::Vector3d& x) const {
    if (spin_radius > 0.0) return Eigen::Vector3d(-x.z(), 0.0, x.x()) / spin_radius;
    return Eigen::Vector3d::UnitX();
  }
};

// Scalar integrals of one element of `Nodes` nodes (eq. 1.7, 3.10–3.12) and its stiffness (eq. 1.6).
template <int Nodes>
struct SolidIntegrals {
  using Scalar = Eigen::Matrix<double, Nodes, Nodes>;
  Scalar n_n;                                     // ∫ N Nᵀ dV
  Scalar n_nd;                                    // ∫ N (d·∇N)ᵀ dV   (convective, §2, §3)
  Scalar nd_nd;                                   // ∫ (d·∇N)(d·∇N)ᵀ dV
  Eigen::Matrix<double, 3 * Nodes, 3 * Nodes> K;  // ∫ Bᵀ D B dV
  // ∫ N (x, 0, z)ᵀ dV / r0²: the centrifugal load per unit ρ V² of a wheelset element (eq. 3.12); zero for
  // the rail (spin_radius 0).
  Eigen::Matrix<double, Nodes, 3> centrifugal;
  double volume = 0;
};
using SolidElementMatrices = SolidIntegrals<20>;

// Element matrices of the hexahedron with nodes x (gmsh order, x unwrapped across a cyclic seam), 3x3x3
// Gauss points. NumericalError naming `element` (the mesh's element index) if det J ≤ 0 at a Gauss point.
SolidIntegrals<20> solid_element_matrices(const HexCoordinates& x, const SolidMaterial& material,
                                          long element, const ConvectionDirection& d = {});
// The same for the 15-node wedge on the wheelset's axis (eq. 3.8): a 4 x 4 collapsed rule on its triangle
// (exact to degree 6) times 3 Gauss points along it.
SolidIntegrals<15> solid_element_matrices(const Eigen::Matrix<double, 15, 3>& x,
                                          const SolidMaterial& material, long element,
                                          const ConvectionDirection& d);

// d·∇N_a (a = 0..19) at the hexahedron's own node `local` (0..19, gmsh order), d taken there: the row of
// the convective derivative (d·∇)w at that node from this element's field (eq. 3.18). NumericalError naming
// `element` if det J ≤ 0 at the node.
Eigen::Matrix<double, 20, 1> convective_gradient_at_node(const HexCoordinates& x, int local,
                                                         const ConvectionDirection& d, long element);

// The geometric (stress) stiffness of the element under the prestress of its nodal displacements u (rows:
// nodes, columns: x, y, z), eq. 3.16: ∫ (∇N) σ(u) (∇N)ᵀ dV with σ = D ε(u), scalar (it acts on each
// component alike). Same quadrature as solid_element_matrices.
Eigen::Matrix<double, 20, 20> stress_stiffness(const HexCoordinates& x, const Eigen::Matrix<double, 20, 3>& u,
                                               const SolidMaterial& material, long element);
Eigen::Matrix<double, 15, 15> stress_stiffness(const Eigen::Matrix<double, 15, 3>& x,
                                               const Eigen::Matrix<double, 15, 3>& u,
                                               const SolidMaterial& material, long element);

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

// ∫ N dΓ over one 8-node face and its area (the journal's averaging coupling, eq. 3.14); NumericalError
// naming `face` if it is degenerate at a Gauss point.
struct FaceShapeIntegral {
  Eigen::Matrix<double, 8, 1> n;
  double area = 0;
};
FaceShapeIntegral face_shape_integral(const FaceCoordinates& x, long face);

}  // namespace railmodal::modal
