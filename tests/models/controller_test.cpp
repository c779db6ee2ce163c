// Tests of the controller options (models/controller.hpp): the ranges declared beside the
// fields are the ones the scenario loader and Validate() check.
#include "acsroute/models/controller.hpp"

#include <gtest/gtest.h>

#include <string>

#include "range_boundaries.hpp"

namespace acsroute {
namespace {

TEST(Controller, LoaderAndValidateRejectTheSameBoundaryValues) {
  using O = ControllerOptions;
  const std::string dir = std::string(ACSROUTE_SOURCE_DIR) + "/tests/data/scenario";
  // The loader takes both gains or neither.
  test_support::ExpectLoaderAndValidateAgree<O>(
      ReadJsonFile(dir + "/paper.json"), dir,
      {{"control",
        "k_a_Nm",
        O::kGainRange,
        [](O& o, double v) { o.k_a = v; },
        {{"k_omega_Nms", O{}.k_omega}}},
       {"control",
        "k_omega_Nms",
        O::kGainRange,
        [](O& o, double v) { o.k_omega = v; },
        {{"k_a_Nm", O{}.k_a}}},
       {"control", "rate_Hz", O::kRateRange, [](O& o, double v) { o.rate = v; }}});
}

TEST(Controller, ValidateNamesTheKeyAndTheRange) {
  ControllerOptions o;
  o.rate = 2e4;
  EXPECT_EQ(test_support::ValidateError(o),
            "control.rate_Hz = 20000: expected a number in [0, 10000]");
}

}  // namespace
}  // namespace acsroute
