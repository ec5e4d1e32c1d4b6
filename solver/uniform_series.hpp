// A uniformly sampled series y_j = y(j·spacing), j = 0…n−1, evaluated anywhere by linear interpolation
// between neighbouring samples: exact at the samples, the first-order hold of a time series, and the
// profile under a contact that advances one sample per step. The roughness profile (periodic) and the
// prescribed contact force (clamped) are both read into one.
#pragma once

#include <Eigen/Dense>
#include <string_view>

namespace railmodal::solver {

class UniformSeries {
 public:
  // Beyond the samples: periodic with period n·spacing (a profile on the cyclic rail), or clamped to
  // [0, (n−1)·spacing] (a time series: the first or last sample outside it).
  enum class Ends { periodic, clamped };
  // InputError naming `what` for fewer than two samples or a spacing that is not positive and finite.
  UniformSeries(Eigen::VectorXd samples, double spacing, Ends ends, std::string_view what);
  double at(double x) const;
  // Abscissa of the last sample, (n−1)·spacing.
  double end() const { return spacing_ * static_cast<double>(samples_.size() - 1); }

 private:
  Eigen::VectorXd samples_;
  double spacing_;
  Ends ends_;
};

}  // namespace railmodal::solver
