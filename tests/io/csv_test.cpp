// The one CSV dialect (io/csv.hpp): RFC 4180 quoting, the number policy (shortest round-trip
// text, empty field when not finite) and records.
#include "acsroute/io/csv.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <string>

#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

TEST(Csv, PlainFieldIsWrittenAsItIs) {
  EXPECT_EQ(CsvField("torque_x"), "torque_x");
  EXPECT_EQ(CsvField(""), "");
  EXPECT_EQ(CsvField("a; b"), "a; b");
}

TEST(Csv, FieldWithCommaOrQuoteIsQuotedWithQuotesDoubled) {
  EXPECT_EQ(CsvField("a, b"), "\"a, b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("\""), "\"\"\"\"");
}

TEST(Csv, FieldWithCarriageReturnIsQuoted) {
  EXPECT_EQ(CsvField("line\rnext"), "\"line\rnext\"");
  EXPECT_EQ(CsvField("line\r\nnext"), "\"line\r\nnext\"");
}

TEST(Csv, FieldWithLineFeedIsQuoted) { EXPECT_EQ(CsvField("line\nnext"), "\"line\nnext\""); }

TEST(Csv, NonFiniteNumberIsEmptyField) {
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::quiet_NaN()), "");
  EXPECT_EQ(CsvNumber(std::numeric_limits<double>::infinity()), "");
  EXPECT_EQ(CsvNumber(-std::numeric_limits<double>::infinity()), "");
  EXPECT_EQ(CsvNumber(std::optional<double>()), "");
  EXPECT_EQ(CsvNumber(std::optional<double>(0.5)), "0.5");
}

TEST(Csv, NumbersAreShortest) {
  EXPECT_EQ(CsvNumber(0.1), "0.1");
  EXPECT_EQ(CsvNumber(5.0), "5");
  EXPECT_EQ(CsvNumber(1e-5), "1e-05");
  EXPECT_EQ(CsvNumber(-0.25), "-0.25");
  EXPECT_EQ(CsvNumber(0.1 + 0.2), "0.30000000000000004");
}

TEST(Csv, NumbersRoundTrip) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::uint64_t> bits;
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    // Random bit patterns cover every exponent and the subnormals.
    const std::uint64_t b = bits(rng);
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string s = CsvNumber(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
    ++checked;
  }
  for (const double v : {0.1, 1.0 / 3.0, kPi, 1e300, 5e-324, 0.105402345678901234})
    EXPECT_EQ(std::strtod(CsvNumber(v).c_str(), nullptr), v);
  EXPECT_GT(checked, 19000);
}

TEST(Csv, IntegersAndFlags) {
  EXPECT_EQ(CsvInteger(107), "107");
  EXPECT_EQ(CsvBool(true), "true");
  EXPECT_EQ(CsvBool(false), "false");
  EXPECT_EQ(CsvBool(std::nullopt), "");
}

TEST(Csv, RowEscapesEachFieldAndEndsWithLineFeed) {
  EXPECT_EQ(CsvRow({"id", CsvNumber(2.5), "a, b", "", CsvNumber(NAN)}), "id,2.5,\"a, b\",,\n");
  EXPECT_EQ(CsvRow({}), "\n");
}

}  // namespace
}  // namespace acsroute
