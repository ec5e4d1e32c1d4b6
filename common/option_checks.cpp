#include "common/option_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <optional>
#include <sstream>
#include <string>

namespace railmodal::checks {
namespace {

// The whole text as a double (strtod: "nan" and "inf" included), or nothing.
std::optional<double> as_real(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

// The whole text as a 64-bit integer, or nothing.
std::optional<long long> as_integer(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), &end, 10);
  if (errno == ERANGE || end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

std::string text_of(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A validator accepting a real number for which `accept` holds; `requirement` completes "must be ...".
CLI::Validator real_check(const std::string& requirement, const std::string& name,
                          const std::function<bool(double)>& accept) {
  return CLI::Validator(
      [requirement, accept](std::string& text) -> std::string {
        const std::optional<double> value = as_real(text);
        if (!value || !accept(*value)) return text + ": must be " + requirement;
        return {};
      },
      name, name);
}

CLI::Validator integer_check(const std::string& requirement, const std::string& name, long long minimum) {
  return CLI::Validator(
      [requirement, minimum](std::string& text) -> std::string {
        const std::optional<long long> value = as_integer(text);
        if (!value || *value < minimum) return text + ": must be " + requirement;
        return {};
      },
      name, name);
}

}  // namespace

CLI::Validator finite() {
  return real_check("a finite number", "FINITE", [](double v) { return std::isfinite(v); });
}

CLI::Validator positive() {
  return real_check("a finite number > 0", "POSITIVE", [](double v) { return std::isfinite(v) && v > 0; });
}

CLI::Validator non_negative() {
  return real_check("a finite number >= 0", "NON-NEGATIVE",
                    [](double v) { return std::isfinite(v) && v >= 0; });
}

CLI::Validator in_range(double low, double high) {
  const std::string range = "[" + text_of(low) + ", " + text_of(high) + "]";
  return real_check("a finite number in " + range, "IN " + range,
                    [low, high](double v) { return std::isfinite(v) && v >= low && v <= high; });
}

CLI::Validator in_open_range(double low, double high) {
  const std::string range = "(" + text_of(low) + ", " + text_of(high) + ")";
  return real_check("a finite number in " + range, "IN " + range,
                    [low, high](double v) { return std::isfinite(v) && v > low && v < high; });
}

CLI::Validator nonzero_or_infinite() {
  return real_check("a number other than 0 (inf allowed), not nan", "NONZERO",
                    [](double v) { return !std::isnan(v) && v != 0; });
}

CLI::Validator positive_integer() {
  return integer_check("a positive integer", "POSITIVE INTEGER", 1);
}

CLI::Validator non_negative_integer() {
  return integer_check("a non-negative integer", "NON-NEGATIVE INTEGER", 0);
}

}  // namespace railmodal::checks
