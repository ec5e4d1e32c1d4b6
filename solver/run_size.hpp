// The size of a time-stepped run before anything is allocated for it: the steps a fixed-step scheme takes
// and the memory of the recorded samples, so that a tool refuses a duration of years at a nanosecond step
// with what the run would need, instead of overflowing its step count or dying in std::bad_alloc
// (docs/usage.md, "Run size").
#pragma once

#include <string>

namespace railmodal::solver {

// More steps than this are refused: a day of stepping at 1 µs a step (the decoupled scheme steps the 10-mode
// test beam in 0.5 µs), and far below where a step count or sample index loses exactness in a double.
inline constexpr double kMaxSteps = 1e11;

struct RunSize {
  double steps = 0.0;    // duration / step (infinite when not finite)
  double samples = 0.0;  // floor(duration / output_interval) + 1
  double bytes = 0.0;    // samples · bytes_per_sample
};

// `bytes_per_sample`: what the run holds in memory per output sample (its recorded series and the copies
// the artifact writer makes of them).
RunSize run_size(double duration, double step, double output_interval, double bytes_per_sample);

// InputError "<subject>: the run would take 2.0e+12 steps and 48 TB of memory for its samples (at most
// 1.0e+11 steps and this machine's 16 GB); <remedy>" when the steps exceed kMaxSteps or are not finite, or
// the samples exceed usable_memory_bytes() (common/resources.hpp).
void require_feasible(const RunSize& size, const std::string& subject, const std::string& remedy);

}  // namespace railmodal::solver
