// The pipeline's verdict qualifiers (pipeline.hpp): the attitude regime of the simulation
// against the linearisation of the bounds, and the warning that the scenario's own gains
// predict a bound above a target even when the one simulated run stays inside.
#include "acsroute/pipeline/pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "acsroute/io/json_reader.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

const std::string kSrc = ACSROUTE_SOURCE_DIR;

bool AnyContains(const std::vector<std::string>& v, const std::string& part) {
  for (const std::string& s : v)
    if (s.find(part) != std::string::npos) return true;
  return false;
}

TEST(Pipeline, AttitudeRegimeBoundariesAreTheDocumentedAngles) {
  EXPECT_EQ(ClassifyAttitudeRegime(0.0), AttitudeRegime::kLinear);
  EXPECT_EQ(ClassifyAttitudeRegime(kLinearRegimeAngle), AttitudeRegime::kLinear);
  EXPECT_EQ(ClassifyAttitudeRegime(std::nextafter(kLinearRegimeAngle, 1.0)),
            AttitudeRegime::kBeyondLinear);
  EXPECT_EQ(ClassifyAttitudeRegime(kTumblingAngle), AttitudeRegime::kBeyondLinear);
  EXPECT_EQ(ClassifyAttitudeRegime(std::nextafter(kTumblingAngle, 4.0)), AttitudeRegime::kTumbling);
  EXPECT_EQ(ClassifyAttitudeRegime(NAN), AttitudeRegime::kTumbling);
  EXPECT_DOUBLE_EQ(kTumblingAngle, kPi / 2);
  EXPECT_STREQ(AttitudeRegimeName(AttitudeRegime::kBeyondLinear), "beyond_linear");
}

TEST(Pipeline, ScenarioGainsPredictingABoundAboveTheTargetWarnEvenWhenTheSimulationStaysInside) {
  const Scenario sc = LoadScenario(kSrc + "/scenarios/paper-l1000.json");
  ASSERT_TRUE(sc.mission.control_gains_given);
  const PipelineResult r = RunPipeline(sc, PipelineOptions{});
  ASSERT_EQ(r.gains_source, GainsSource::kScenario);
  ASSERT_TRUE(r.predicted && r.simulation);
  const double target = sc.mission.targets.max_displacement;
  // The shipped paper gains (k_a = 0.05, k_omega = 0.37) predict more than the 15 m target
  // (docs/paper-reproduction.md); whatever the number, the warning follows the comparison.
  ASSERT_GT(r.predicted->max_displacement, target);
  EXPECT_EQ(r.verdict, Verdict::kFeasible);
  EXPECT_TRUE(AnyContains(r.warnings, "predicted displacement bound")) << r.warnings.size();
  if (r.simulation->max_displacement <= target) {
    EXPECT_TRUE(AnyContains(r.warnings, "stays inside"));
  }
  EXPECT_EQ(r.attitude_regime, AttitudeRegime::kLinear);

  // Designed gains meet the targets by construction: no such warning.
  PipelineOptions retune;
  retune.force_tune = true;
  const PipelineResult t = RunPipeline(sc, retune);
  ASSERT_EQ(t.gains_source, GainsSource::kTuned);
  EXPECT_FALSE(AnyContains(t.warnings, "predicted"));
}

TEST(Pipeline, AnAttitudeErrorBeyondTheLinearRegimeIsNamed) {
  // Start 20 deg off the reference about one axis: the error starts beyond 0.1 rad.
  nlohmann::json j = ReadJsonFile(kSrc + "/scenarios/paper-l1000.json");
  j["simulation"]["initial_attitude_error_deg"] = {20, 0, 0};
  const Scenario sc = ParseScenario(j, "tilted.json", kSrc + "/scenarios");
  PipelineOptions o;
  o.tune = false;
  const PipelineResult r = RunPipeline(sc, o);
  ASSERT_TRUE(r.simulation);
  EXPECT_GE(r.simulation->max_attitude_error_angle, 20 * kRadPerDeg * (1 - 1e-9));
  EXPECT_EQ(r.attitude_regime, AttitudeRegime::kBeyondLinear);
  const bool named = AnyContains(r.reasons, "beyond the linear regime") ||
                     AnyContains(r.warnings, "beyond the linear regime");
  EXPECT_TRUE(named);
  for (const ConfirmationRow& c : r.confirmation) {
    if (c.exceeded) {
      EXPECT_NE(c.note.find("beyond the linear regime"), std::string::npos) << c.note;
    }
  }
}

}  // namespace
}  // namespace acsroute
