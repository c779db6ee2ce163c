// `acsroute passes` on the terminal (console_summary.hpp).
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "acsroute/math/angles.hpp"
#include "acsroute/models/time.hpp"
#include "acsroute/report/console_summary.hpp"
#include "acsroute/report/format.hpp"

namespace acsroute {

ReportDocument BuildPassesSummary(const Scenario& sc, const PassSearchOptions& o,
                                  const std::vector<Pass>& passes) {
  ReportDocument doc;
  doc.title = "acsroute passes: " + sc.name;
  auto utc = [&](double t) {
    if (!sc.mission.epoch || !std::isfinite(t)) return fmt::format("t = {:.1f} s", t);
    return FormatUtc(AddSeconds(sc.mission.epoch->utc, t), 1);
  };
  auto deg = [](double rad) {
    return std::isfinite(rad) ? FormatNumber(rad * kDegPerRad, 3) : std::string("-");
  };
  doc.subtitle = fmt::format("{} days from {}{}", FormatNumber(o.span / 86400.0, 4), utc(o.from),
                             o.best ? ", each start chosen for the largest smallest hard margin"
                                    : ", each start chosen for the largest geometric margin");
  ReportTable t{"Passes on which the route's start comes within the off-nadir limit",
                {"#", "imaging start (UTC)", "end (UTC)", "duration s",
                 "off-nadir start/mid/end deg", "Sun min deg", "verdict", "binding (margin)"},
                {},
                {},
                {}};
  int feasible = 0;
  for (const Pass& p : passes) {
    const StartScreen& s = p.screen;
    std::string verdict = "geometry", binding = p.reason;
    ReportStatus status = ReportStatus::kFail;
    if (p.feasible && p.check) {
      verdict = p.check->feasible           ? "feasible"
                : p.check->geometry_failure ? "geometry"
                                            : "infeasible";
      binding = p.binding_check.empty()
                    ? "-"
                    : fmt::format("{} ({})", p.binding_check,
                                  FormatMargin(std::isfinite(p.binding_margin)
                                                   ? std::optional<double>(p.binding_margin)
                                                   : std::nullopt));
      status = p.check->feasible ? ReportStatus::kOk : ReportStatus::kFail;
      if (p.check->feasible) ++feasible;
    }
    t.rows.push_back({std::to_string(p.number), utc(p.start), utc(s.end),
                      FormatNumber(s.end - p.start, 4),
                      fmt::format("{} / {} / {}", deg(s.off_nadir_start), deg(s.off_nadir_middle),
                                  deg(s.off_nadir_end)),
                      deg(s.sun_elevation_min), verdict, binding});
    t.row_status.push_back(status);
  }
  doc.verdict = fmt::format("{}: {} of {} passes feasible",
                            feasible > 0 ? "feasible" : "infeasible", feasible, passes.size());
  doc.verdict_status = feasible > 0 ? ReportStatus::kOk : ReportStatus::kFail;
  ReportSection s{"passes", "Passes", {}};
  if (passes.empty())
    s.blocks.push_back(ReportParagraph{
        "The route's start never comes within limits.max_off_nadir_deg of the nadir in the "
        "search window.",
        ReportStatus::kFail});
  else
    s.blocks.push_back(t);
  doc.sections.push_back(std::move(s));
  return doc;
}

}  // namespace acsroute
