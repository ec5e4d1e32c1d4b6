#include "modal/solid_element.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "common/error.hpp"
#include "common/log.hpp"
#include "mesher/gauss_legendre.hpp"
#include "mesher/rail_mesh_element.hpp"
#include "mesher/section_element.hpp"
#include "mesher/wedge15_element.hpp"

namespace railmodal::modal {

namespace {

using mesher::kGauss3Points;
using mesher::kGauss3Weights;

[[noreturn]] void fail(const char* what, long index, const char* problem, double value) {
  std::ostringstream msg;
  msg << what << ' ' << index << ": " << problem << " (" << value << ")";
  throw NumericalError(msg.str());
}

// Lamé constants of the isotropic material (eq. 1.6).
struct Lame {
  double lambda, mu;
};

Lame lame(const SolidMaterial& m) {
  return {m.young * m.poisson / ((1 + m.poisson) * (1 - 2 * m.poisson)), m.young / (2 * (1 + m.poisson))};
}

// K_{ai,bj} += w (λ ∂_i N_a ∂_j N_b + μ (∂_j N_a ∂_i N_b + δ_ij ∇N_a·∇N_b)): BᵀDB written per node pair.
template <int Nodes>
void add_stiffness(Eigen::Matrix<double, 3 * Nodes, 3 * Nodes>& K, const Eigen::Matrix<double, Nodes, 3>& dNx,
                   const Lame& c, double w) {
  const Eigen::Matrix<double, Nodes, Nodes> gradients = dNx * dNx.transpose();
  for (int a = 0; a < Nodes; ++a) {
    for (int b = 0; b < Nodes; ++b) {
      const Eigen::Matrix3d outer = dNx.row(a).transpose() * dNx.row(b);  // ∂_i N_a ∂_j N_b
      K.template block<3, 3>(3 * a, 3 * b) += w * (c.lambda * outer + c.mu * outer.transpose() +
                                                   c.mu * gradients(a, b) * Eigen::Matrix3d::Identity());
    }
  }
}

// A quadrature point of a reference element: shape functions, their reference derivatives, weight.
template <int Nodes>
struct ReferencePoint {
  Eigen::Matrix<double, Nodes, 1> N;
  Eigen::Matrix<double, Nodes, 3> dN;
  double weight;
};

const std::vector<ReferencePoint<20>>& hex20_points() {
  static const std::vector<ReferencePoint<20>> points = [] {
    std::vector<ReferencePoint<20>> out;
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q)
        for (int r = 0; r < 3; ++r) {
          const mesher::Hex20Shape s =
              mesher::hex20_shape(kGauss3Points[p], kGauss3Points[q], kGauss3Points[r]);
          out.push_back({s.N, s.dN, kGauss3Weights[p] * kGauss3Weights[q] * kGauss3Weights[r]});
        }
    return out;
  }();
  return points;
}

const std::vector<ReferencePoint<15>>& wedge15_points() {
  static const std::vector<ReferencePoint<15>> points = [] {
    std::vector<ReferencePoint<15>> out;
    for (const mesher::TrianglePoint& t : mesher::triangle_rule(4))
      for (int r = 0; r < 3; ++r) {
        const mesher::Wedge15Shape s = mesher::wedge15_shape(t.u, t.v, kGauss3Points[r]);
        out.push_back({s.N, s.dN, t.weight * kGauss3Weights[r]});
      }
    return out;
  }();
  return points;
}

// Eqs. 1.5–1.7, 3.10–3.12 summed over the reference element's quadrature points.
template <int Nodes>
SolidIntegrals<Nodes> integrate(const Eigen::Matrix<double, Nodes, 3>& x, const SolidMaterial& material,
                                long element, const ConvectionDirection& d,
                                const std::vector<ReferencePoint<Nodes>>& points) {
  SolidIntegrals<Nodes> e;
  e.n_n.setZero();
  e.n_nd.setZero();
  e.nd_nd.setZero();
  e.K.setZero();
  e.centrifugal.setZero();
  const Lame c = lame(material);
  for (const ReferencePoint<Nodes>& p : points) {
    const Eigen::Matrix3d J = p.dN.transpose() * x;  // J_ij = ∂x_j/∂ξ_i (eq. 1.5)
    const double det = J.determinant();
    if (!(det > 0.0)) fail("solid element", element, "non-positive Jacobian determinant", det);
    const double w = p.weight * det;
    const Eigen::Matrix<double, Nodes, 3> dNx = p.dN * J.inverse().transpose();  // ∂N/∂x_j
    const Eigen::Vector3d position = x.transpose() * p.N;
    const Eigen::Matrix<double, Nodes, 1> dNd = dNx * d.at(position);  // d·∇N
    e.n_n += w * p.N * p.N.transpose();
    e.n_nd += w * p.N * dNd.transpose();
    e.nd_nd += w * dNd * dNd.transpose();
    add_stiffness<Nodes>(e.K, dNx, c, w);
    if (d.spin_radius > 0.0)
      e.centrifugal +=
          (w / (d.spin_radius * d.spin_radius)) * p.N * Eigen::RowVector3d(position.x(), 0.0, position.z());
    e.volume += w;
  }
  return e;
}

// Eq. 3.16 over the reference element's quadrature points.
template <int Nodes>
Eigen::Matrix<double, Nodes, Nodes> integrate_stress_stiffness(
    const Eigen::Matrix<double, Nodes, 3>& x, const Eigen::Matrix<double, Nodes, 3>& u,
    const SolidMaterial& material, long element, const std::vector<ReferencePoint<Nodes>>& points) {
  const Lame c = lame(material);
  Eigen::Matrix<double, Nodes, Nodes> k = Eigen::Matrix<double, Nodes, Nodes>::Zero();
  for (const ReferencePoint<Nodes>& p : points) {
    const Eigen::Matrix3d J = p.dN.transpose() * x;
    const double det = J.determinant();
    if (!(det > 0.0)) fail("solid element", element, "non-positive Jacobian determinant", det);
    const Eigen::Matrix<double, Nodes, 3> dNx = p.dN * J.inverse().transpose();
    const Eigen::Matrix3d gradient = u.transpose() * dNx;  // ∂u_i/∂x_j
    const Eigen::Matrix3d strain = 0.5 * (gradient + gradient.transpose());
    const Eigen::Matrix3d stress =
        c.lambda * strain.trace() * Eigen::Matrix3d::Identity() + 2.0 * c.mu * strain;
    k += (p.weight * det) * dNx * stress * dNx.transpose();
  }
  return k;
}

}  // namespace

void validate(const SolidMaterial& m, const std::string& source) {
  auto require = [&](bool ok, const char* field, double value, const char* condition) {
    if (!ok) throw InputError(log::cat(source, ": ", field, " must be ", condition, ", got ", value));
  };
  require(m.young > 0 && std::isfinite(m.young), "young (E)", m.young, "positive");
  require(m.poisson > -1 && m.poisson < 0.5, "poisson (nu)", m.poisson, "in (-1, 0.5)");
  require(m.density > 0 && std::isfinite(m.density), "density (rho)", m.density, "positive");
}

SolidIntegrals<20> solid_element_matrices(const HexCoordinates& x, const SolidMaterial& material,
                                          long element, const ConvectionDirection& d) {
  return integrate<20>(x, material, element, d, hex20_points());
}

SolidIntegrals<15> solid_element_matrices(const Eigen::Matrix<double, 15, 3>& x,
                                          const SolidMaterial& material, long element,
                                          const ConvectionDirection& d) {
  return integrate<15>(x, material, element, d, wedge15_points());
}

Eigen::Matrix<double, 20, 20> stress_stiffness(const HexCoordinates& x, const Eigen::Matrix<double, 20, 3>& u,
                                               const SolidMaterial& material, long element) {
  return integrate_stress_stiffness<20>(x, u, material, element, hex20_points());
}

Eigen::Matrix<double, 15, 15> stress_stiffness(const Eigen::Matrix<double, 15, 3>& x,
                                               const Eigen::Matrix<double, 15, 3>& u,
                                               const SolidMaterial& material, long element) {
  return integrate_stress_stiffness<15>(x, u, material, element, wedge15_points());
}

Eigen::Matrix<double, 20, 1> convective_gradient_at_node(const HexCoordinates& x, int local,
                                                         const ConvectionDirection& d, long element) {
  const auto& r = mesher::kHex20Reference[static_cast<std::size_t>(local)];
  const mesher::Hex20Shape s = mesher::hex20_shape(r[0], r[1], r[2]);
  const Eigen::Matrix3d J = s.dN.transpose() * x;  // as at a Gauss point (eq. 1.5)
  const double det = J.determinant();
  if (!(det > 0.0)) fail("solid element", element, "non-positive Jacobian determinant at a node", det);
  const Eigen::Matrix<double, 20, 3> dNx = s.dN * J.inverse().transpose();
  return dNx * d.at(x.row(local).transpose());
}

Matrix60d expand_to_dofs(const Matrix20d& scalar, double factor) {
  Matrix60d m = Matrix60d::Zero();
  for (int a = 0; a < 20; ++a)
    for (int b = 0; b < 20; ++b)
      for (int i = 0; i < 3; ++i) m(3 * a + i, 3 * b + i) = factor * scalar(a, b);
  return m;
}

namespace {

// The 3x3 Gauss points of an 8-node face: shape, tangents ∂X/∂ξ, ∂X/∂η, and the weight times the area
// element |∂X/∂ξ × ∂X/∂η|, passed to `add`; NumericalError naming `face` where the face is degenerate.
template <class Add>
void for_face_points(const FaceCoordinates& x, long face, const char* what, Add add) {
  for (int p = 0; p < 3; ++p) {
    for (int q = 0; q < 3; ++q) {
      const mesher::Quad8Shape s = mesher::quad8_shape(kGauss3Points[p], kGauss3Points[q]);
      const Eigen::Matrix<double, 3, 2> T = x.transpose() * s.dN;
      const Eigen::Vector3d normal = T.col(0).cross(T.col(1));
      const double dA = normal.norm();
      if (!(dA > 0.0)) fail(what, face, "degenerate surface Jacobian", dA);
      add(s, T, normal, kGauss3Weights[p] * kGauss3Weights[q] * dA);
    }
  }
}

}  // namespace

FaceIntegrals face_integrals(const FaceCoordinates& x, long face) {
  FaceIntegrals f;
  f.n_n.setZero();
  f.n_nx.setZero();
  for_face_points(x, face, "bed face",
                  [&](const mesher::Quad8Shape& s, const Eigen::Matrix<double, 3, 2>& T,
                      const Eigen::Vector3d& normal, double w) {
                    // The bed's ∂/∂x is along the face (eq. 2.14): x must lie in its tangent plane.
                    const double dA = normal.norm();
                    if (std::abs(normal.x()) > 1e-9 * dA)
                      fail("bed face", face, "x is not tangential to the face, n_x/|n|", normal.x() / dA);
                    // Surface gradient ∇_Γ N = T (TᵀT)⁻¹ ∂N/∂ξᵀ; its x component is the tangential ∂N/∂x.
                    const Eigen::Matrix<double, 8, 3> grad =
                        s.dN * (T.transpose() * T).inverse() * T.transpose();
                    f.n_n += w * s.N * s.N.transpose();
                    f.n_nx += w * s.N * grad.col(0).transpose();
                    f.area += w;
                  });
  return f;
}

FaceShapeIntegral face_shape_integral(const FaceCoordinates& x, long face) {
  FaceShapeIntegral f;
  f.n.setZero();
  for_face_points(
      x, face, "journal face",
      [&](const mesher::Quad8Shape& s, const Eigen::Matrix<double, 3, 2>&, const Eigen::Vector3d&, double w) {
        f.n += w * s.N;
        f.area += w;
      });
  return f;
}

}  // namespace railmodal::modal
