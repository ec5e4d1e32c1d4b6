// The numeric option validators: NaN and the infinities fail every real check (CLI::Range and
// CLI::PositiveNumber pass NaN), each check's range is its own, integers say "integer" and print no limits.
#include "common/option_checks.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace railmodal::checks {
namespace {

// The error of parsing `--x <value>` into a double (or a long) checked by `check`; "" when accepted.
template <class Value>
std::string parse_error(const CLI::Validator& check, const std::string& value) {
  CLI::App app;
  Value x{};
  app.add_option("--x", x)->check(check);
  std::vector<std::string> args{value, "--x"};  // CLI11 parses a reversed vector
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return {};
}

TEST(OptionChecks, NonFiniteNumbersFailEveryRealCheck) {
  for (const CLI::Validator& check :
       {finite(), positive(), non_negative(), in_range(-1.0, 1.0), in_open_range(-1.0, 1.0)}) {
    for (const std::string bad : {"nan", "inf", "-inf", "NaN", "1e400", "abc", ""}) {
      const std::string error = parse_error<double>(check, bad);
      EXPECT_NE(error.find("--x"), std::string::npos) << bad << ": " << error;
      EXPECT_NE(error.find("must be a finite number"), std::string::npos) << bad << ": " << error;
    }
    EXPECT_EQ(parse_error<double>(check, "0.5"), "");
  }
}

TEST(OptionChecks, EachRangeIsItsOwn) {
  EXPECT_EQ(parse_error<double>(finite(), "-1e300"), "");
  EXPECT_NE(parse_error<double>(positive(), "0").find("--x: 0: must be a finite number > 0"),
            std::string::npos);
  EXPECT_EQ(parse_error<double>(non_negative(), "0"), "");
  EXPECT_NE(parse_error<double>(non_negative(), "-0.1").find(">= 0"), std::string::npos);
  EXPECT_NE(parse_error<double>(in_range(0, 1), "1.5").find("in [0, 1]"), std::string::npos);
  EXPECT_EQ(parse_error<double>(in_range(0, 1), "1"), "");
  // Poisson's ratio: the end points of (-1, 0.5) are not materials (the elasticity matrix is singular).
  EXPECT_NE(parse_error<double>(in_open_range(-1, 0.5), "0.5").find("in (-1, 0.5)"), std::string::npos);
  EXPECT_NE(parse_error<double>(in_open_range(-1, 0.5), "-1"), "");
  EXPECT_EQ(parse_error<double>(in_open_range(-1, 0.5), "0.4999"), "");
  EXPECT_EQ(parse_error<double>(nonzero_or_infinite(), "inf"), "");
  EXPECT_EQ(parse_error<double>(nonzero_or_infinite(), "-0.3"), "");
  EXPECT_NE(parse_error<double>(nonzero_or_infinite(), "nan"), "");
  EXPECT_NE(parse_error<double>(nonzero_or_infinite(), "0"), "");
}

TEST(OptionChecks, IntegersSayIntegerAndPrintNoLimits) {
  const std::string error = parse_error<long>(positive_integer(), "-1");
  EXPECT_NE(error.find("--x: -1: must be a positive integer"), std::string::npos) << error;
  EXPECT_LT(error.size(), 80u) << error;
  EXPECT_NE(parse_error<long>(positive_integer(), "0"), "");
  EXPECT_NE(parse_error<long>(positive_integer(), "2.5"), "");
  EXPECT_NE(parse_error<long>(positive_integer(), "nan"), "");
  EXPECT_EQ(parse_error<long>(positive_integer(), "7"), "");
  EXPECT_EQ(parse_error<long>(non_negative_integer(), "0"), "");
  EXPECT_NE(parse_error<long>(non_negative_integer(), "-1").find("must be a non-negative integer"),
            std::string::npos);
  EXPECT_NE(parse_error<long>(non_negative_integer(), "99999999999999999999"), "");
}

}  // namespace
}  // namespace railmodal::checks
