#include "solver/uniform_series.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/log.hpp"

namespace railmodal::solver {

UniformSeries::UniformSeries(Eigen::VectorXd samples, double spacing, Ends ends, std::string_view what)
    : samples_(std::move(samples)), spacing_(spacing), ends_(ends) {
  if (samples_.size() < 2 || !(spacing > 0.0) || !std::isfinite(spacing))
    throw InputError(log::cat(what, ": need at least two samples and a positive spacing, got ",
                              samples_.size(), " samples at ", spacing));
}

double UniformSeries::at(double x) const {
  const Eigen::Index n = samples_.size();
  if (ends_ == Ends::clamped) {
    const double position = std::clamp(x / spacing_, 0.0, static_cast<double>(n - 1));
    const auto cell = std::min(static_cast<Eigen::Index>(position), n - 2);
    const double fraction = position - static_cast<double>(cell);
    return (1.0 - fraction) * samples_(cell) + fraction * samples_(cell + 1);
  }
  const double position = std::fmod(x, spacing_ * static_cast<double>(n)) / spacing_;
  const double cell = std::floor(position);
  const double fraction = position - cell;
  const Eigen::Index j = ((static_cast<Eigen::Index>(cell) % n) + n) % n;
  return (1.0 - fraction) * samples_(j) + fraction * samples_((j + 1) % n);
}

}  // namespace railmodal::solver
