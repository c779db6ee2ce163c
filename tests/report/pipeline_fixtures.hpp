#pragma once
// A pipeline result assembled by hand from the real pieces (reference, screen, simulation) of a
// shipped scenario, with a hand-filled tuning result, so that the report tests do not depend on
// the tuner. Shared by feasibility_report_test and console_summary_test.

#include <string>

#include "acsroute/analysis/bounds.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/pipeline/pipeline.hpp"

namespace acsroute::report_test {

inline const std::string kSourceDir = ACSROUTE_SOURCE_DIR;

// A hand-made tuning result at the scenario's gains, with bounds from the analytic loop model
// for a disturbance envelope of 1e-6 N m per axis (the order of the paper scenario's inertia
// error torque); the prediction numbers are placeholders of the right size.
inline TuningResult HandTuning(const Scenario& sc) {
  TuningResult t;
  t.feasible = true;
  t.k_a = sc.mission.control.k_a;
  t.k_omega = sc.mission.control.k_omega;
  t.binding = {"displacement"};
  t.solvers = {{"nlopt", true, SolverTermination::kConverged, t.k_a, t.k_omega, -1.2,
                "XTOL_REACHED", 41, 0.004, 0.0},
               {"ipopt", true, SolverTermination::kConverged, t.k_a, t.k_omega, -1.2,
                "Optimal Solution Found", 12, 0.02, 0.0}};
  t.solvers_agree = true;
  t.agreement = "NLopt and Ipopt agree to 1e-6 in ln k_a and ln k_omega.";
  t.verdict = "The targets are reachable.";
  t.predicted.k_a = t.k_a;
  t.predicted.k_omega = t.k_omega;
  for (int i = 0; i < 3; ++i)
    t.predicted.axes[i] =
        ComputeAxisBounds(sc.mission.spacecraft.J_B(i, i), t.k_a, t.k_omega, 1e-6);
  t.predicted.max_displacement = 12.0;
  t.predicted.max_dV_along = 6e-4;
  t.predicted.max_dV_cross = 4e-4;
  return t;
}

struct Built {
  Scenario sc;
  PipelineResult r;
};

// The pipeline's result assembled from its parts. simulate: closed loop with rows kept; tuned:
// the hand tuning result and a confirmation table with one exceeded row.
inline Built Build(const std::string& scenario, bool simulate, bool tuned) {
  Built b{LoadScenario(kSourceDir + "/scenarios/" + scenario), {}};
  const Scenario& sc = b.sc;
  PipelineResult& r = b.r;
  const ReferenceGenerator gen = sc.reference_generator();
  r.reference = SynthesizeReference(gen, sc.reference_options());
  r.reference_summary = Summarize(r.reference);
  r.check = CheckFeasibility(gen, sc.reference_options(), sc.mission.spacecraft,
                             sc.mission.disturbances, FeasibilityOptions{});
  r.control = sc.mission.control;
  r.gains_source = tuned ? GainsSource::kTuned : GainsSource::kScenario;
  if (tuned) r.tuning = HandTuning(sc);
  if (simulate && !r.reference.failure) {
    const SimulationModel m{gen, r.reference, sc.mission.spacecraft, sc.mission.disturbances};
    r.simulation = Simulate(m, sc.mission.control, sc.simulation,
                            [&](const SimulationRow& row) { r.rows.push_back(row); });
    if (tuned) {
      const SimulationSummary& s = *r.simulation;
      r.confirmation = {
          {"max_displacement_m", 12.0, s.max_displacement, s.max_displacement / 12.0, false, ""},
          // Deliberately exceeded, to see the flag.
          {"max_image_velocity_error_along_m_s", 0.5 * s.max_dV_along, s.max_dV_along, 2.0, true,
           "torque saturation"}};
    }
  }
  r.verdict = r.reference.failure ? Verdict::kGeometry
                                  : (r.check.feasible ? Verdict::kFeasible : Verdict::kInfeasible);
  r.reasons = r.check.reasons;
  return b;
}

}  // namespace acsroute::report_test
