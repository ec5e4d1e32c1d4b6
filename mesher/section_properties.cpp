// Section properties on the 8-node section mesh (see section_properties.hpp).
#include "mesher/section_properties.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <array>

#include "common/error.hpp"
#include "common/log.hpp"
#include "mesher/section_element.hpp"

namespace railmodal::mesher {

namespace {

// One Gauss point of one element mapped to the section: position, weight·det J, N and ∂N/∂(y, z).
struct MappedPoint {
  Point2 position;
  double weight = 0;
  Eigen::Matrix<double, 8, 1> N;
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
        p.N = s.N;
        p.dN_dyz = s.dN * jac.inverse().transpose();
        visit(q, p);
      }
    }
  }
}

// The Laplacian K = ∫ ∇N ∇Nᵀ dA shared by the torsion and flexure problems, factored once. K is singular
// (the warping functions are defined up to a constant, and their loads sum to zero): the value at node 0
// is pinned to 0.
class PinnedLaplacian {
 public:
  explicit PinnedLaplacian(const SectionMesh& mesh) : mesh_(mesh) {
    std::vector<Eigen::Triplet<double>> triplets;
    for_each_gauss_point(mesh, [&](Eigen::Index q, const MappedPoint& p) {
      const Eigen::Matrix<double, 8, 8> ke = p.weight * p.dN_dyz * p.dN_dyz.transpose();
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b < 8; ++b)
          if (mesh.quads(q, a) != 0 && mesh.quads(q, b) != 0)
            triplets.emplace_back(mesh.quads(q, a), mesh.quads(q, b), ke(a, b));
    });
    triplets.emplace_back(0, 0, 1.0);
    Eigen::SparseMatrix<double> K(mesh.node_count(), mesh.node_count());
    K.setFromTriplets(triplets.begin(), triplets.end());
    solver_.compute(K);
    if (solver_.info() != Eigen::Success)
      throw NumericalError("section properties: the warping stiffness is singular");
  }

  // The nodal load ∫ load(N, ∂N/∂(y, z), r) dA, r from the centroid, with the pinned entry dropped.
  template <class Load>
  Eigen::VectorXd load(const Point2& centroid, Load&& element_load) const {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(mesh_.node_count());
    for_each_gauss_point(mesh_, [&](Eigen::Index q, const MappedPoint& p) {
      const Eigen::Matrix<double, 8, 1> fe = p.weight * element_load(p, p.position - centroid);
      for (int a = 0; a < 8; ++a) f[mesh_.quads(q, a)] += fe[a];
    });
    f[0] = 0.0;
    return f;
  }

  Eigen::VectorXd solve(const Eigen::VectorXd& f) const { return solver_.solve(f); }

 private:
  const SectionMesh& mesh_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

// ωᵀ f of the torsion warping function (origin at the centroid): J = I_p − ωᵀ f.
double warping_energy(const PinnedLaplacian& laplacian, const Point2& centroid) {
  const Eigen::VectorXd f = laplacian.load(centroid, [](const MappedPoint& p, const Point2& r) {
    return Eigen::Matrix<double, 8, 1>(r.y() * p.dN_dyz.col(0) - r.x() * p.dN_dyz.col(1));
  });
  return laplacian.solve(f).dot(f);
}

// The Poisson-effect part h of the flexural shear strain for g = y (g_axis 0) or g = z (1), r from the
// centroid: div h = 2ν g and curl h = ∂h_z/∂y − ∂h_y/∂z = 2ν ∂g/∂y z − 2ν ∂g/∂z y, so that γ = ∇χ + h
// is compatible with the lateral strains −ν σ_xx/E (docs/mesher.md).
Point2 poisson_strain(int g_axis, const Point2& r, double nu) {
  const double y = r.x(), z = r.y(), half_difference = 0.5 * (y * y - z * z);
  return g_axis == 0 ? Point2(nu * half_difference, nu * y * z) : Point2(nu * y * z, -nu * half_difference);
}

// The two flexure solutions' shear strains γ_g = ∇χ_g + h_g integrated against each other and their moment
// about the centroid: energy(g, g') = ∫ γ_g·γ_g' dA, moment(g) = ∫ (y γ_g,z − z γ_g,y) dA.
struct FlexureIntegrals {
  Eigen::Matrix2d energy = Eigen::Matrix2d::Zero();
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
};

FlexureIntegrals flexure_integrals(const SectionMesh& mesh, const PinnedLaplacian& laplacian,
                                   const Point2& centroid, double nu) {
  std::array<Eigen::VectorXd, 2> chi;
  for (int g = 0; g < 2; ++g) {
    chi[g] = laplacian.solve(laplacian.load(centroid, [&](const MappedPoint& p, const Point2& r) {
      return Eigen::Matrix<double, 8, 1>(-p.dN_dyz * poisson_strain(g, r, nu) - 2 * (1 + nu) * r[g] * p.N);
    }));
  }
  FlexureIntegrals in;
  for_each_gauss_point(mesh, [&](Eigen::Index q, const MappedPoint& p) {
    const Point2 r = p.position - centroid;
    Eigen::Matrix2d gamma;  // column g: γ_g = (γ_xy, γ_xz)
    for (int g = 0; g < 2; ++g) {
      Point2 gradient = Point2::Zero();
      for (int a = 0; a < 8; ++a) gradient += chi[g][mesh.quads(q, a)] * p.dN_dyz.row(a).transpose();
      gamma.col(g) = gradient + poisson_strain(g, r, nu);
      in.moment[g] += p.weight * (r.x() * gamma(1, g) - r.y() * gamma(0, g));
    }
    in.energy += p.weight * gamma.transpose() * gamma;
  });
  return in;
}

}  // namespace

SectionProperties section_properties(const SectionMesh& mesh, double poisson) {
  if (!(poisson > -1.0 && poisson < 0.5))
    throw InputError(log::cat("section properties: Poisson ratio must be in (-1, 0.5), got ", poisson));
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
  const PinnedLaplacian laplacian(mesh);
  s.torsion_constant = s.I_yy + s.I_zz - warping_energy(laplacian, s.centroid);

  // A unit shear force V_y (column 0) or V_z (column 1) bends with (a, b) = −c/E, c = I⁻¹ e: the
  // resultant of τ = G γ over the section is −E I (a, b) (docs/mesher.md); E/G = 2(1 + ν).
  s.poisson = poisson;
  const FlexureIntegrals in = flexure_integrals(mesh, laplacian, s.centroid, poisson);
  const Eigen::Matrix2d c = (Eigen::Matrix2d() << s.I_zz, s.I_yz, s.I_yz, s.I_yy).finished().inverse();
  const double e_over_g = 2 * (1 + poisson);
  auto kappa = [&](int axis) {
    return e_over_g * e_over_g / (s.area * c.col(axis).dot(in.energy * c.col(axis)));
  };
  s.kappa_z = kappa(0);
  s.kappa_y = kappa(1);
  // M_x = ∫ (y τ_xz − z τ_xy) dA = y_s V_z − z_s V_y about the centroid.
  s.shear_centre = s.centroid + Point2(-c.col(1).dot(in.moment), c.col(0).dot(in.moment)) / e_over_g;
  return s;
}

}  // namespace railmodal::mesher
