// The exponential-integrator functions of docs/integrators.md (4.9):
//     phi1(z) = (e^z - 1) / z,   phi2(z) = (e^z - 1 - z) / z^2,
// evaluated without cancellation near z = 0 (Taylor series for |z| < 1).
#pragma once

#include <complex>

namespace railmodal::solver {

struct PhiValues {
  std::complex<double> exp;   // e^z
  std::complex<double> phi1;  // (e^z - 1) / z, 1 at z = 0
  std::complex<double> phi2;  // (e^z - 1 - z) / z^2, 1/2 at z = 0
};

PhiValues phi_functions(std::complex<double> z);

}  // namespace railmodal::solver
