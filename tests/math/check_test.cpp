// Tests of the always-on check macros (math/check.hpp).
#include "acsroute/math/check.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace acsroute {
namespace {

std::string MessageOf(void (*f)()) {
  try {
    f();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

TEST(Check, PassingChecksDoNothing) {
  EXPECT_NO_THROW(ACSROUTE_THROW_UNLESS(1 + 1 == 2));
  EXPECT_NO_THROW(ACSROUTE_CHECK_EQ(3, 3));
  EXPECT_NO_THROW(ACSROUTE_CHECK_LT(2.5, 3.0));
  EXPECT_NO_THROW(ACSROUTE_CHECK_GE(4, 4));
}

TEST(Check, FailureNamesTheConditionFileAndLine) {
  const std::string m = MessageOf([] { ACSROUTE_THROW_UNLESS(2 < 1); });
  EXPECT_NE(m.find("check_test.cpp:"), std::string::npos) << m;
  EXPECT_NE(m.find("check failed: 2 < 1"), std::string::npos) << m;
}

TEST(Check, ComparisonFailurePrintsBothValues) {
  const std::string m = MessageOf([] {
    const int wheels = 4, entries = 3;
    ACSROUTE_CHECK_EQ(entries, wheels);
  });
  EXPECT_NE(m.find("check failed: entries == wheels (entries = 3, wheels = 4)"), std::string::npos)
      << m;
}

TEST(Check, OperandsAreEvaluatedOnce) {
  int calls = 0;
  auto next = [&calls] { return ++calls; };
  ACSROUTE_CHECK_GT(next(), 0);
  EXPECT_EQ(calls, 1);
}

}  // namespace
}  // namespace acsroute
