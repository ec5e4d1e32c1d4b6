// Section properties on the 8-node section mesh (see section_properties.hpp).
#include "mesher/section_properties.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "common/error.hpp"
#include "mesher/section_element.hpp"

namespace railmodal::mesher {

namespace {

// One Gauss point of one element mapped to the section: position, weight·det J and ∂N/∂(y, z).
struct MappedPoint {
  Point2 position;
  double weight = 0;
  Eigen::Matrix<double, 8, 2> dN_dyz;
};

// Calls visit(element, point) at the 3x3 Gauss points of every quadrilateral.
template <class Visit>
void for_each_gauss_point(const SectionMesh& mesh, Visit&& visit) {
  for (Eigen::Index q = 0; q < mesh.quad_count(); ++q) {
    Eigen::Matrix<double, 8, 2> x;
    for (int a = 0; a < 8; ++a) x.row(a) = mesh.nodes.row(mesh.quads(q, a));
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const Quad8Shape s = quad8_shape(kGauss3Points[i], kGauss3Points[j]);
        const Eigen::Matrix2d jac = s.dN.transpose() * x;  // ∂(y, z)/∂(ξ, η)
        MappedPoint p;
        p.position = x.transpose() * s.N;
        p.weight = kGauss3Weights[i] * kGauss3Weights[j] * jac.determinant();
        p.dN_dyz = s.dN * jac.inverse().transpose();
        visit(q, p);
      }
    }
  }
}

// Solves K ω = f for the warping function (origin at the centroid) and returns ωᵀ f.
// K is singular (ω is defined up to a constant, and f sums to zero): ω is pinned to 0 at node 0.
double warping_energy(const SectionMesh& mesh, const Point2& centroid) {
  const Eigen::Index n = mesh.node_count();
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
  for_each_gauss_point(mesh, [&](Eigen::Index q, const MappedPoint& p) {
    const Point2 r = p.position - centroid;
    const Eigen::Matrix<double, 8, 8> ke = p.weight * p.dN_dyz * p.dN_dyz.transpose();
    for (int a = 0; a < 8; ++a) {
      const int ia = mesh.quads(q, a);
      if (ia == 0) continue;
      f[ia] += p.weight * (r.y() * p.dN_dyz(a, 0) - r.x() * p.dN_dyz(a, 1));
      for (int b = 0; b < 8; ++b) {
        const int ib = mesh.quads(q, b);
        if (ib != 0) triplets.emplace_back(ia, ib, ke(a, b));
      }
    }
  });
  triplets.emplace_back(0, 0, 1.0);
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(K);
  if (solver.info() != Eigen::Success)
    throw NumericalError("section torsion: the warping stiffness is singular");
  const Eigen::VectorXd omega = solver.solve(f);
  return omega.dot(f);
}

}  // namespace

SectionProperties section_properties(const SectionMesh& mesh) {
  SectionProperties s;
  Point2 first_moment = Point2::Zero();
  for_each_gauss_point(mesh, [&](Eigen::Index, const MappedPoint& p) {
    s.area += p.weight;
    first_moment += p.weight * p.position;
  });
  s.centroid = first_moment / s.area;
  for_each_gauss_point(mesh, [&](Eigen::Index, const MappedPoint& p) {
    const Point2 r = p.position - s.centroid;
    s.I_yy += p.weight * r.y() * r.y();
    s.I_zz += p.weight * r.x() * r.x();
    s.I_yz += p.weight * r.x() * r.y();
  });
  s.torsion_constant = s.I_yy + s.I_zz - warping_energy(mesh, s.centroid);
  return s;
}

}  // namespace railmodal::mesher
