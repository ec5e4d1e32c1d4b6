#include "modal/beam_element.hpp"

#include <array>
#include <cmath>
#include <string>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::modal {

namespace {

using Row4d = Eigen::RowVector4d;

// Hermite cubic shape functions and their x-derivatives at ξ = s/h ∈ [0, 1] (eq. 1.1).
struct ShapeValues {
  Row4d n, nx, nxx;
};

ShapeValues hermite_shape(double xi, double h) {
  const double xi2 = xi * xi, xi3 = xi2 * xi;
  ShapeValues v;
  v.n << 1 - 3 * xi2 + 2 * xi3, h * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3, h * (xi3 - xi2);
  v.nx << (-6 * xi + 6 * xi2) / h, 1 - 4 * xi + 3 * xi2, (6 * xi - 6 * xi2) / h, 3 * xi2 - 2 * xi;
  v.nxx << (-6 + 12 * xi) / (h * h), (-4 + 6 * xi) / h, (6 - 12 * xi) / (h * h), (6 * xi - 2) / h;
  return v;
}

// 4-point Gauss–Legendre on [−1, 1]: exact to degree 7, and the highest
// integrand degree here is 6 (NᵀN, two cubics).
constexpr std::array<double, 4> kGaussPoints = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                                0.8611363115940526};
constexpr std::array<double, 4> kGaussWeights = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                                 0.3478548451374538};

void require(bool ok, const std::string& source, const std::string& field, double value,
             const std::string& condition) {
  if (!ok) throw InputError(log::cat(source, ": ", field, " must be ", condition, ", got ", value));
}

double number_at(const nlohmann::json& parameters, const char* key, const std::string& source) {
  if (!parameters.contains(key) || !parameters.at(key).is_number()) {
    throw InputError(source + ": parameter '" + std::string(key) + "' missing or not a number");
  }
  return parameters.at(key).get<double>();
}

}  // namespace

void validate(const BeamProperties& p, const std::string& source) {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  const auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };
  require(positive(p.young), source, "young (E)", p.young, "positive");
  require(positive(p.second_moment), source, "second-moment (I)", p.second_moment, "positive");
  require(positive(p.mass_per_length), source, "mass-per-length (rho A)", p.mass_per_length, "positive");
  require(non_negative(p.bed_stiffness), source, "bed-stiffness (k)", p.bed_stiffness, "non-negative");
  require(non_negative(p.bed_damping), source, "bed-damping (c)", p.bed_damping, "non-negative");
}

nlohmann::json to_json(const BeamProperties& p) {
  return {{"young", p.young},
          {"second-moment", p.second_moment},
          {"mass-per-length", p.mass_per_length},
          {"bed-stiffness", p.bed_stiffness},
          {"bed-damping", p.bed_damping}};
}

BeamProperties beam_properties_from_json(const nlohmann::json& parameters, const std::string& source) {
  BeamProperties p;
  p.young = number_at(parameters, "young", source);
  p.second_moment = number_at(parameters, "second-moment", source);
  p.mass_per_length = number_at(parameters, "mass-per-length", source);
  p.bed_stiffness = number_at(parameters, "bed-stiffness", source);
  p.bed_damping = number_at(parameters, "bed-damping", source);
  validate(p, source);
  return p;
}

HermiteIntegrals hermite_integrals(double h) {
  HermiteIntegrals integrals{Matrix4d::Zero(), Matrix4d::Zero(), Matrix4d::Zero(), Matrix4d::Zero()};
  for (std::size_t g = 0; g < kGaussPoints.size(); ++g) {
    const ShapeValues v = hermite_shape(0.5 * (1.0 + kGaussPoints[g]), h);
    const double dx = 0.5 * h * kGaussWeights[g];  // dx = (h/2) dξ_gauss
    integrals.n_n += dx * v.n.transpose() * v.n;
    integrals.nxx_nxx += dx * v.nxx.transpose() * v.nxx;
    integrals.n_nx += dx * v.n.transpose() * v.nx;
    integrals.nx_nx += dx * v.nx.transpose() * v.nx;
  }
  return integrals;
}

BeamElementMatrices beam_element_matrices(double h, const BeamProperties& p) {
  const HermiteIntegrals in = hermite_integrals(h);
  const double rho_a = p.mass_per_length, k = p.bed_stiffness, c = p.bed_damping;
  return {.M = rho_a * in.n_n,                      // eq. 2.1
          .K = p.bending_stiffness() * in.nxx_nxx,  // eq. 2.1
          .G = rho_a * in.n_nx,                     // eq. 2.2
          .A = rho_a * in.nx_nx,                    // eq. 2.2
          .Kw = k * in.n_n,                         // eq. 2.4
          .Cw = c * in.n_n,                         // eq. 2.4
          .Kcw = -c * in.n_nx};                     // eq. 2.4
}

}  // namespace railmodal::modal
