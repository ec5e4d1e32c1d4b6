// The 20-node serendipity hexahedron (formulation §1): reference node positions in gmsh type 17 order,
// shape functions and their derivatives.
#pragma once

#include <Eigen/Dense>
#include <array>

namespace railmodal::mesher {

inline constexpr std::array<std::array<double, 3>, 20> kHex20Reference = {{
    {-1, -1, -1}, {1, -1, -1}, {1, 1, -1},  {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1},
    {-1, 1, 1},   {0, -1, -1}, {-1, 0, -1}, {-1, -1, 0}, {1, 0, -1},  {1, -1, 0}, {0, 1, -1},
    {1, 1, 0},    {-1, 1, 0},  {0, -1, 1},  {-1, 0, 1},  {1, 0, 1},   {0, 1, 1},
}};

struct Hex20Shape {
  Eigen::Matrix<double, 20, 1> N;   // shape functions
  Eigen::Matrix<double, 20, 3> dN;  // ∂N/∂ξ, ∂N/∂η, ∂N/∂ζ
};

inline Hex20Shape hex20_shape(double xi, double eta, double zeta) {
  Hex20Shape s;
  const double r[3] = {xi, eta, zeta};
  for (int a = 0; a < 20; ++a) {
    const auto& c = kHex20Reference[a];
    const int zero = c[0] == 0 ? 0 : c[1] == 0 ? 1 : c[2] == 0 ? 2 : -1;
    if (zero < 0) {
      // Corner: ⅛ Π(1 + r_i c_i) (Σ r_i c_i − 2).
      const double f[3] = {1 + r[0] * c[0], 1 + r[1] * c[1], 1 + r[2] * c[2]};
      const double g = r[0] * c[0] + r[1] * c[1] + r[2] * c[2] - 2;
      s.N[a] = 0.125 * f[0] * f[1] * f[2] * g;
      for (int i = 0; i < 3; ++i) {
        const double others = f[(i + 1) % 3] * f[(i + 2) % 3];
        s.dN(a, i) = 0.125 * others * c[i] * (g + f[i]);
      }
    } else {
      // Mid-edge node with c_zero = 0: ¼ (1 − r_zero²) Π_{i ≠ zero} (1 + r_i c_i).
      const int j = (zero + 1) % 3, k = (zero + 2) % 3;
      const double fz = 1 - r[zero] * r[zero], fj = 1 + r[j] * c[j], fk = 1 + r[k] * c[k];
      s.N[a] = 0.25 * fz * fj * fk;
      s.dN(a, zero) = -0.5 * r[zero] * fj * fk;
      s.dN(a, j) = 0.25 * fz * c[j] * fk;
      s.dN(a, k) = 0.25 * fz * fj * c[k];
    }
  }
  return s;
}

}  // namespace railmodal::mesher
