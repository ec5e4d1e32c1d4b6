#include "solver/phi_functions.hpp"

#include <array>
#include <cmath>

namespace railmodal::solver {
namespace {

// 1/(k+2)!, k = 0..20: the series of phi2 (4.9). For |z| < 1 the first
// omitted term is below 1/23! ~ 4e-23, far under double rounding.
constexpr int series_terms = 21;

constexpr std::array<double, series_terms> phi2_coefficients() {
  std::array<double, series_terms> c{};
  double factorial = 2.0;  // (k+2)! for k = 0
  for (int k = 0; k < series_terms; ++k) {
    c[k] = 1.0 / factorial;
    factorial *= k + 3;
  }
  return c;
}

}  // namespace

PhiValues phi_functions(std::complex<double> z) {
  PhiValues values;
  values.exp = std::exp(z);
  if (std::abs(z) < 1.0) {
    // phi2 by Horner; phi1 = 1 + z phi2 adds a small correction to 1 and
    // does not cancel (4.9).
    static constexpr auto c = phi2_coefficients();
    std::complex<double> p = c[series_terms - 1];
    for (int k = series_terms - 2; k >= 0; --k) p = c[k] + z * p;
    values.phi2 = p;
    values.phi1 = 1.0 + z * values.phi2;
  } else {
    // |z| >= 1: e^z - 1 and phi1 - 1 lose at most a few bits here.
    values.phi1 = (values.exp - 1.0) / z;
    values.phi2 = (values.phi1 - 1.0) / z;
  }
  return values;
}

}  // namespace railmodal::solver
