#pragma once
/// @file scenario.hpp
/// A scenario: the mission model plus the options of the analyses run on it (gain design,
/// simulation). What io's LoadScenario returns and what the pipeline, the CLI and the sweeps
/// take. Layer: pipeline.

#include <string>

#include "acsroute/analysis/tuning.hpp"
#include "acsroute/guidance/guidance.hpp"
#include "acsroute/models/mission.hpp"
#include "acsroute/simulation/propagate.hpp"
#include "acsroute/simulation/simulation.hpp"

namespace acsroute {

struct Scenario {
  std::string name;                ///< "name"; defaults to the file stem
  std::string description;         ///< "description"
  std::string source;              ///< the file it was loaded from, as given
  MissionModel mission;            ///< the physics and the requirements, immutable after loading
  TuningOptions tuning;            ///< section "tuning" (gain design options)
  SimulationOptions simulation;    ///< section "simulation"
  PropagationOptions propagation;  ///< section "propagation" (`propagate`, docs/propagation.md)

  /// Reference synthesis options from the mission's imaging span, sampling and limits.
  ReferenceOptions reference_options() const { return MakeReferenceOptions(mission); }
  /// A generator bound to the mission's models (the scenario must outlive it).
  ReferenceGenerator reference_generator() const { return MakeReferenceGenerator(mission); }
};

}  // namespace acsroute
