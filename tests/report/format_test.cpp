// Tests of the report's number and tick formatting (report/format.hpp).
#include "acsroute/report/format.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace acsroute {
namespace {

TEST(ReportFormat, NumbersHaveFourSignificantDigitsAndNoPaddedExponents) {
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(1234.5678), "1235");
  EXPECT_EQ(FormatNumber(0.012345678), "0.01235");
  EXPECT_EQ(FormatNumber(1.5), "1.5");
  EXPECT_EQ(FormatNumber(-2.0), "-2");
  EXPECT_EQ(FormatNumber(1.23456e-5), "1.235e-5");
  EXPECT_EQ(FormatNumber(6378137.0), "6.378e6");
  EXPECT_EQ(FormatNumber(1e-3), "0.001");
  EXPECT_EQ(FormatNumber(3.14159, 3), "3.14");
  EXPECT_EQ(FormatNumber(NAN), "n/a");
  EXPECT_EQ(FormatNumber(INFINITY), "∞");
  EXPECT_EQ(FormatNumber(-INFINITY), "-∞");
  EXPECT_EQ(FormatQuantity(1e-3, "N m"), "0.001 N m");
  EXPECT_EQ(FormatQuantity(2.0, ""), "2");
}

TEST(ReportFormat, MarginsArePercentagesUpToTenfoldAndFactorsBeyond) {
  EXPECT_EQ(FormatMargin(0.123), "+12.3%");
  EXPECT_EQ(FormatMargin(-0.04), "-4.0%");
  EXPECT_EQ(FormatMargin(0.0), "+0.0%");
  // A margin too small for one decimal keeps its sign and two digits: never "-0.0%".
  EXPECT_EQ(FormatMargin(-5.2e-5), "-0.0052%");
  EXPECT_EQ(FormatMargin(3e-9), "+3e-07%");
  EXPECT_EQ(FormatMargin(8.5), "+850.0%");
  EXPECT_EQ(FormatMargin(9.0), "10×");     // the value a tenth of the limit
  EXPECT_EQ(FormatMargin(180.0), "181×");  // the example
  EXPECT_EQ(FormatMargin(9.69e10 - 1), "9.69e10×");
  EXPECT_EQ(FormatMargin(std::nullopt), "-");
  EXPECT_EQ(FormatMargin(std::numeric_limits<double>::quiet_NaN()), "n/a");
}

TEST(ReportFormat, TicksAreOneTwoFiveMultiplesInsideTheRange) {
  const std::vector<double> t = NiceTicks(-0.37, 1.12, 6);
  ASSERT_GE(t.size(), 4u);
  const double step = t[1] - t[0];
  // The step is 1, 2 or 5 times a power of ten (to rounding of the multiplication, 1e-12).
  const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  EXPECT_TRUE(std::abs(mant - 1) < 1e-9 || std::abs(mant - 2) < 1e-9 || std::abs(mant - 5) < 1e-9)
      << mant;
  for (double v : t) {
    EXPECT_GE(v, -0.37);
    EXPECT_LE(v, 1.12);
  }
  EXPECT_NE(std::find(t.begin(), t.end(), 0.0), t.end()) << "0 must be an exact tick";
  EXPECT_EQ(NiceTicks(2.0, 2.0).size(), 1u);
  EXPECT_EQ(FormatTicks({0.0, 0.2, 0.4}, 0.2), (std::vector<std::string>{"0", "0.2", "0.4"}));
  EXPECT_EQ(FormatTicks({-0.001, 0.0, 0.001}, 0.001),
            (std::vector<std::string>{"-0.001", "0", "0.001"}));
  EXPECT_EQ(FormatTicks({2e-5, 4e-5}, 2e-5), (std::vector<std::string>{"2e-5", "4e-5"}));
  EXPECT_EQ(FormatTicks({1.5e-4, 2e-4}, 5e-5), (std::vector<std::string>{"1.5e-4", "2e-4"}));
  EXPECT_EQ(FormatTicks({0, 1000, 2000}, 1000), (std::vector<std::string>{"0", "1000", "2000"}));
}

}  // namespace
}  // namespace acsroute
