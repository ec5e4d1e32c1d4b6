// The 8-node serendipity quadrilateral (formulation §1): reference node
// positions, shape functions, their derivatives and the 3x3 Gauss rule.
// Node order as gmsh type 16: corners 0–3 counter-clockwise, then the mid-side
// nodes of edges 0–1, 1–2, 2–3, 3–0.
#pragma once

#include <Eigen/Dense>
#include <array>

namespace railmodal::mesher {

inline constexpr std::array<std::array<double, 2>, 8> kQuad8Reference = {
    {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {0, -1}, {1, 0}, {0, 1}, {-1, 0}}};

struct Quad8Shape {
  Eigen::Matrix<double, 8, 1> N;   // shape functions
  Eigen::Matrix<double, 8, 2> dN;  // ∂N/∂ξ, ∂N/∂η
};

inline Quad8Shape quad8_shape(double xi, double eta) {
  Quad8Shape s;
  for (int a = 0; a < 8; ++a) {
    const double xa = kQuad8Reference[a][0], ya = kQuad8Reference[a][1];
    if (a < 4) {
      s.N[a] = 0.25 * (1 + xi * xa) * (1 + eta * ya) * (xi * xa + eta * ya - 1);
      s.dN(a, 0) = 0.25 * xa * (1 + eta * ya) * (2 * xi * xa + eta * ya);
      s.dN(a, 1) = 0.25 * ya * (1 + xi * xa) * (xi * xa + 2 * eta * ya);
    } else if (xa == 0) {
      s.N[a] = 0.5 * (1 - xi * xi) * (1 + eta * ya);
      s.dN(a, 0) = -xi * (1 + eta * ya);
      s.dN(a, 1) = 0.5 * ya * (1 - xi * xi);
    } else {
      s.N[a] = 0.5 * (1 + xi * xa) * (1 - eta * eta);
      s.dN(a, 0) = 0.5 * xa * (1 - eta * eta);
      s.dN(a, 1) = -eta * (1 + xi * xa);
    }
  }
  return s;
}

// 3-point Gauss–Legendre rule on [−1, 1], exact for polynomials of degree 5.
inline constexpr std::array<double, 3> kGauss3Points = {-0.7745966692414834, 0.0, 0.7745966692414834};
inline constexpr std::array<double, 3> kGauss3Weights = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

}  // namespace railmodal::mesher
