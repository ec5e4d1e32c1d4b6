// phi1, phi2 (docs/integrators.md (4.9)) against a long-double reference: a
// 60-term Taylor series for |z| < 4 and the closed formula beyond, both in
// 64-bit-mantissa arithmetic, so the reference is ~1000x more accurate than
// the double results it judges.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/phi_functions.hpp"

namespace {

using railmodal::solver::phi_functions;
using LongComplex = std::complex<long double>;

LongComplex reference_phi(int order, LongComplex z) {
  if (std::abs(z) < 4.0L) {
    LongComplex sum = 0, term = 1;
    long double factorial = 1;
    for (int k = 1; k <= order; ++k) factorial *= k;
    term /= factorial;  // z^0 / order!
    for (int k = 0; k < 60; ++k) {
      sum += term;
      term *= z / static_cast<long double>(k + order + 1);
    }
    return sum;
  }
  const LongComplex e = std::exp(z);
  return order == 1 ? (e - 1.0L) / z : (e - 1.0L - z) / (z * z);
}

double relative_error(std::complex<double> value, LongComplex reference) {
  return static_cast<double>(std::abs(LongComplex(value) - reference) / std::abs(reference));
}

TEST(PhiFunctions, ValuesAtZero) {
  const auto phi = phi_functions(0.0);
  EXPECT_EQ(phi.exp, 1.0);
  EXPECT_EQ(phi.phi1, 1.0);
  EXPECT_EQ(phi.phi2, 0.5);
}

// Over |z| from 1e-12 (where the naive formula loses every digit) to 300 and
// all directions of the left and right half planes, the relative error stays
// within a few units of round-off: 4e-15 allows ~18 ulp, while the naive
// (e^z - 1 - z)/z^2 is wrong by 100% at |z| = 1e-6.
TEST(PhiFunctions, MatchLongDoubleReferenceWithoutCancellation) {
  double worst1 = 0, worst2 = 0;
  for (int decade = -12; decade <= 2; ++decade)
    for (double mantissa : {1.0, 0.37, 0.99, 1.01, 3.0}) {
      const double radius = mantissa * std::pow(10.0, decade);
      for (int direction = 0; direction < 16; ++direction) {
        const double angle = 2.0 * std::numbers::pi * direction / 16.0 + 0.01;
        const std::complex<double> z = std::polar(radius, angle);
        const auto phi = phi_functions(z);
        worst1 = std::max(worst1, relative_error(phi.phi1, reference_phi(1, LongComplex(z))));
        worst2 = std::max(worst2, relative_error(phi.phi2, reference_phi(2, LongComplex(z))));
      }
    }
  EXPECT_LT(worst1, 4e-15);
  EXPECT_LT(worst2, 4e-15);
  std::printf("phi1 worst relative error %.2e, phi2 %.2e\n", worst1, worst2);
}

}  // namespace
