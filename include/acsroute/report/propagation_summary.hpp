#pragma once
/// @file propagation_summary.hpp
/// What `acsroute propagate` prints on the terminal (console_summary.hpp's conventions): a
/// ReportDocument rendered with RenderText. Layer: report.

#include "acsroute/io/scenario.hpp"
#include "acsroute/report/report.hpp"
#include "acsroute/simulation/propagate.hpp"

namespace acsroute {

/// `propagate`: the frame and the disturbances acting, the span, step and steps, the initial and
/// final attitude relative to LVLH (3-2-1 roll, pitch, yaw in deg) and rates, the largest rate,
/// the drift of the total angular momentum and of the body's kinetic energy. The verdict is "ok".
ReportDocument BuildPropagationSummary(const Scenario& scenario, const PropagationOptions& options,
                                       const PropagationSummary& summary);

}  // namespace acsroute
