#include "modal/critical_speed.hpp"

#include <cmath>

#include "common/error.hpp"
#include "modal/shifted_pencil.hpp"

namespace railmodal::modal {

CriticalSpeedCheck check_critical_speed(const FeModel& fe, double speed, double relative_width) {
  CriticalSpeedCheck check;
  check.speed = speed;
  if (speed == 0.0) {
    check.below = 0;
    return check;
  }
  ShiftedPencil pencil(fe.K + fe.Kw, fe.A);  // K + Kw − σA with σ = V²
  // Critical speeds below v, or nullopt where K + Kw − v²A is singular to round-off (v critical itself).
  const auto count_below = [&](double v) -> std::optional<Eigen::Index> {
    try {
      pencil.factorize(v * v);
      return pencil.negative_pivots();
    } catch (const NumericalError&) {
      return std::nullopt;
    }
  };
  const double v = std::abs(speed);
  check.below = count_below(v);
  if (!check.supercritical()) return check;
  double low = 0.0, high = v;  // count_below(low) == 0 < count_below(high)
  while (high - low > relative_width * high) {
    const double middle = 0.5 * (low + high);
    const std::optional<Eigen::Index> count = count_below(middle);
    if (count && *count == 0)
      low = middle;
    else
      high = middle;  // a singular middle is a critical speed itself: the lowest is at or below it
  }
  check.lowest_low = low;
  check.lowest_high = high;
  return check;
}

}  // namespace railmodal::modal
