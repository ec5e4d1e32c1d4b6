// Errors that reach the user: every message names the input (file, dataset,
// field or option) and the problem, so a stage tool can print it on one line.
#pragma once

#include <stdexcept>
#include <string>

namespace railmodal {

// A bad input (file, option, dataset) or an impossible request.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A numerical failure that must not pass silently (missed modes, defective
// eigenvalues that could not be handled, a singular factorisation...).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace railmodal
