#include "modal/timoshenko_foundation.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::modal {

void validate(const TimoshenkoOnFoundation& beam) {
  auto require = [](bool ok, const char* field, double value) {
    if (!ok) throw InputError(log::cat("Timoshenko beam on a foundation: bad ", field, " = ", value));
  };
  require(beam.young > 0 && std::isfinite(beam.young), "young", beam.young);
  require(beam.poisson > -1 && beam.poisson < 0.5, "poisson", beam.poisson);
  require(beam.density > 0 && std::isfinite(beam.density), "density", beam.density);
  require(beam.area > 0 && std::isfinite(beam.area), "area", beam.area);
  require(beam.second_moment > 0 && std::isfinite(beam.second_moment), "second_moment", beam.second_moment);
  require(beam.shear_coefficient > 0 && std::isfinite(beam.shear_coefficient), "shear_coefficient",
          beam.shear_coefficient);
  require(beam.foundation_stiffness >= 0 && std::isfinite(beam.foundation_stiffness), "foundation_stiffness",
          beam.foundation_stiffness);
}

TimoshenkoBranches timoshenko_branches(const TimoshenkoOnFoundation& beam, double k) {
  validate(beam);
  const double shear = beam.shear_coefficient * beam.young / (2 * (1 + beam.poisson)) * beam.area;  // κGA
  const double bending = beam.young * beam.second_moment * k * k, k_f = beam.foundation_stiffness;  // EI k²
  const double k11 = shear * k * k + k_f, k22 = bending + shear;
  const double m1 = beam.density * beam.area, m2 = beam.density * beam.second_moment;
  // m1 m2 λ² − (k11 m2 + k22 m1) λ + det K = 0, det K = κGA EI k⁴ + k_f (EI k² + κGA) written out (k11 k22 −
  // k12² would cancel when κGA is large); the lower root as 2c / (b + √(b² − 4ac)), free of the
  // cancellation of b − √(b² − 4ac).
  const double a = m1 * m2, b = k11 * m2 + k22 * m1, c = shear * bending * k * k + k_f * k22;
  const double root = std::sqrt(std::max(b * b - 4 * a * c, 0.0));
  return {std::sqrt(2 * c / (b + root)), std::sqrt((b + root) / (2 * a))};
}

}  // namespace railmodal::modal
