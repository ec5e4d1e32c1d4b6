#include "solver/run_size.hpp"

#include <cmath>
#include <limits>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/resources.hpp"

namespace railmodal::solver {

RunSize run_size(double duration, double step, double output_interval, double bytes_per_sample) {
  constexpr double infinite = std::numeric_limits<double>::infinity();
  const auto ratio = [&](double interval) {
    const double r = duration / interval;
    return std::isfinite(r) && r >= 0.0 ? r : infinite;
  };
  RunSize size;
  size.steps = ratio(step);
  size.samples = std::floor(ratio(output_interval) + 1e-9) + 1.0;
  size.bytes = size.samples * bytes_per_sample;
  return size;
}

void require_feasible(const RunSize& size, const std::string& subject, const std::string& remedy) {
  const double memory = usable_memory_bytes();
  if (size.steps <= kMaxSteps && size.bytes <= memory) return;
  throw InputError(log::cat(subject, ": the run would take ", format_count(size.steps), " steps and ",
                            format_bytes(size.bytes), " of memory for its ", format_count(size.samples),
                            " samples (at most ", format_count(kMaxSteps), " steps and this machine's ",
                            format_bytes(memory), "); ", remedy));
}

}  // namespace railmodal::solver
