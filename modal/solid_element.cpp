#include "modal/solid_element.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "common/log.hpp"
#include "mesher/rail_mesh_element.hpp"
#include "mesher/section_element.hpp"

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
void add_stiffness(Matrix60d& K, const Eigen::Matrix<double, 20, 3>& dNx, const Lame& c, double w) {
  const Matrix20d gradients = dNx * dNx.transpose();
  for (int a = 0; a < 20; ++a) {
    for (int b = 0; b < 20; ++b) {
      const Eigen::Matrix3d outer = dNx.row(a).transpose() * dNx.row(b);  // ∂_i N_a ∂_j N_b
      K.block<3, 3>(3 * a, 3 * b) += w * (c.lambda * outer + c.mu * outer.transpose() +
                                          c.mu * gradients(a, b) * Eigen::Matrix3d::Identity());
    }
  }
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

SolidElementMatrices solid_element_matrices(const HexCoordinates& x, const SolidMaterial& material,
                                            long element) {
  SolidElementMatrices e;
  e.n_n.setZero();
  e.n_nx.setZero();
  e.nx_nx.setZero();
  e.K.setZero();
  const Lame c = lame(material);
  for (int p = 0; p < 3; ++p) {
    for (int q = 0; q < 3; ++q) {
      for (int r = 0; r < 3; ++r) {
        const mesher::Hex20Shape s =
            mesher::hex20_shape(kGauss3Points[p], kGauss3Points[q], kGauss3Points[r]);
        const Eigen::Matrix3d J = s.dN.transpose() * x;  // J_ij = ∂x_j/∂ξ_i (eq. 1.5)
        const double det = J.determinant();
        if (!(det > 0.0)) fail("solid element", element, "non-positive Jacobian determinant", det);
        const double w = kGauss3Weights[p] * kGauss3Weights[q] * kGauss3Weights[r] * det;
        const Eigen::Matrix<double, 20, 3> dNx = s.dN * J.inverse().transpose();  // ∂N/∂x_j
        e.n_n += w * s.N * s.N.transpose();
        e.n_nx += w * s.N * dNx.col(0).transpose();
        e.nx_nx += w * dNx.col(0) * dNx.col(0).transpose();
        add_stiffness(e.K, dNx, c, w);
        e.volume += w;
      }
    }
  }
  return e;
}

Matrix60d expand_to_dofs(const Matrix20d& scalar, double factor) {
  Matrix60d m = Matrix60d::Zero();
  for (int a = 0; a < 20; ++a)
    for (int b = 0; b < 20; ++b)
      for (int i = 0; i < 3; ++i) m(3 * a + i, 3 * b + i) = factor * scalar(a, b);
  return m;
}

FaceIntegrals face_integrals(const FaceCoordinates& x, long face) {
  FaceIntegrals f;
  f.n_n.setZero();
  f.n_nx.setZero();
  for (int p = 0; p < 3; ++p) {
    for (int q = 0; q < 3; ++q) {
      const mesher::Quad8Shape s = mesher::quad8_shape(kGauss3Points[p], kGauss3Points[q]);
      const Eigen::Matrix<double, 3, 2> T = x.transpose() * s.dN;  // tangents ∂X/∂ξ, ∂X/∂η
      const Eigen::Vector3d normal = T.col(0).cross(T.col(1));
      const double dA = normal.norm();
      if (!(dA > 0.0)) fail("bed face", face, "degenerate surface Jacobian", dA);
      // The bed's ∂/∂x is along the face (eq. 2.14): x must lie in its tangent plane.
      if (std::abs(normal.x()) > 1e-9 * dA)
        fail("bed face", face, "x is not tangential to the face, n_x/|n|", normal.x() / dA);
      // Surface gradient ∇_Γ N = T (TᵀT)⁻¹ ∂N/∂ξᵀ; its x component is the tangential ∂N/∂x.
      const Eigen::Matrix<double, 8, 3> grad = s.dN * (T.transpose() * T).inverse() * T.transpose();
      const double w = kGauss3Weights[p] * kGauss3Weights[q] * dA;
      f.n_n += w * s.N * s.N.transpose();
      f.n_nx += w * s.N * grad.col(0).transpose();
      f.area += w;
    }
  }
  return f;
}

}  // namespace railmodal::modal
