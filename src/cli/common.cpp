#include "common.hpp"

#include <fmt/format.h>

namespace acsroute::cli {

void AddScenarioAndJson(CLI::App& app, std::string& scenario, bool& json, const std::string& what) {
  app.add_option("SCENARIO", scenario, "scenario JSON file")->required();
  app.add_flag("--json", json, "print " + what + " as JSON (stable keys, units in names)");
}

void PrintJsonOrSummary(bool json, const std::function<nlohmann::json()>& make_json,
                        const std::function<ReportDocument()>& make_summary) {
  if (json)
    fmt::print("{}\n", make_json().dump(2));
  else
    fmt::print("{}", RenderText(make_summary()));
}

}  // namespace acsroute::cli
