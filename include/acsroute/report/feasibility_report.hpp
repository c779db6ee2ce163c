#pragma once
/// @file feasibility_report.hpp
/// The acsroute report of one scenario (issue 6): a ReportDocument assembled from the scenario
/// and its pipeline result, in the outline - summary verdict and margins; inputs; checks;
/// gains and how they were chosen; predicted vs simulated; plots (ground map, attitude error,
/// displacement, image-velocity errors, wheel torque, wheel momentum, route curvature). Render it
/// with RenderHtml / WriteHtmlReport or RenderMarkdown / WriteMarkdownReport (report.hpp).
/// docs/reports.md explains every section and how to read each plot. Layer: io/report.

#include <string>
#include <vector>

#include "acsroute/io/scenario.hpp"
#include "acsroute/pipeline/pipeline.hpp"
#include "acsroute/report/report.hpp"

namespace acsroute {

/// The section ids in order: "summary", "inputs", "checks", "gains", "confirmation", "plots".
const std::vector<std::string>& FeasibilityReportSectionIds();

/// The plot ids of the "plots" section in order, each present when its data is: "ground-map",
/// "attitude-error", "displacement", "image-velocity-error", "wheel-torque", "wheel-momentum",
/// "curvature". A plot without data is replaced by a sentence saying what is missing.
const std::vector<std::string>& FeasibilityReportPlotIds();

/// Builds the report. Units in the document: angles of the attitude error in arcsec, geodetic
/// coordinates and look angles in degrees, everything else SI with the unit printed. Uses
/// `result.rows` (PipelineOptions::keep_series) for the simulated time series, and
/// `result.check.series` for the required torque, momentum and the route curvature; a result
/// without them (no simulation, geometry failure) gives sentences instead of plots. The ground
/// track of the simulated observation point comes from SimulationRow::p_EoT_actual_E. Never
/// throws for a PipelineResult the pipeline produced (gains that are not > 0 are reported, not
/// thrown); throws std::invalid_argument only if `scenario.route` is null.
ReportDocument BuildFeasibilityReport(const Scenario& scenario, const PipelineResult& result);

}  // namespace acsroute
