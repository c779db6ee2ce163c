#pragma once
// What the one-scenario commands (reference, check, simulate, tune, run) share: the SCENARIO
// argument with --json, and printing either the JSON or the terminal summary.

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "acsroute/report/report.hpp"

namespace acsroute::cli {

/// Adds the required positional SCENARIO (a scenario JSON file) and the --json flag; `what` is
/// what --json prints ("the result", "the summary").
void AddScenarioAndJson(CLI::App& app, std::string& scenario, bool& json, const std::string& what);

/// Prints `make_json()` indented by 2 (with --json), else RenderText(make_summary()), on stdout.
/// Only the chosen one is built.
void PrintJsonOrSummary(bool json, const std::function<nlohmann::json()>& make_json,
                        const std::function<ReportDocument()>& make_summary);

}  // namespace acsroute::cli
