// Validators of the stage tools' numeric options, so that every number a user types is checked where it is
// parsed: finite (CLI11's CLI::Range and CLI::PositiveNumber let NaN through, every comparison with NaN
// being false, and print the limits of the type for an integer), in its range, an integer where one is
// meant. A rejected value ends in the one line
//   railmodal-<tool>: error: --modal-damping: inf: must be a finite number >= 0 (see --help)
// Use: app.add_option("--speed", speed, "...")->check(railmodal::checks::non_negative());
#pragma once

#include <CLI/CLI.hpp>

namespace railmodal::checks {

// A finite real number (not NaN, not ±inf).
CLI::Validator finite();
// A finite real number > 0.
CLI::Validator positive();
// A finite real number >= 0.
CLI::Validator non_negative();
// A finite real number in [low, high].
CLI::Validator in_range(double low, double high);
// A finite real number in (low, high), the end points excluded (Poisson's ratio in (-1, 0.5)).
CLI::Validator in_open_range(double low, double high);
// A real number that is not NaN and not zero; ±inf allowed (a radius: inf is a straight profile).
CLI::Validator nonzero_or_infinite();
// An integer >= 1 (decimal digits, within the range of a 64-bit integer).
CLI::Validator positive_integer();
// An integer >= 0.
CLI::Validator non_negative_integer();

}  // namespace railmodal::checks
