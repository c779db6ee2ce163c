#include "acsroute/report/propagation_summary.hpp"

#include <fmt/format.h>

#include <string>
#include <utility>
#include <vector>

#include "acsroute/math/angles.hpp"
#include "acsroute/report/format.hpp"

namespace acsroute {
namespace {

std::string Q(double v, std::string_view unit) { return FormatQuantity(v, unit); }

std::string Vec(const Eigen::Vector3d& v, std::string_view unit) {
  return fmt::format("({}, {}, {}) {}", FormatNumber(v.x()), FormatNumber(v.y()),
                     FormatNumber(v.z()), unit);
}

}  // namespace

ReportDocument BuildPropagationSummary(const Scenario& sc, const PropagationOptions& o,
                                       const PropagationSummary& s) {
  ReportDocument d;
  d.title = "Open-loop propagation: " + sc.name;
  d.verdict = "ok";
  d.verdict_status = ReportStatus::kOk;
  const DisturbanceModel& dist = sc.mission.disturbances;
  std::vector<std::string> acting;
  if (dist.gravity_gradient) acting.emplace_back("gravity gradient");
  if (dist.aerodynamic.enabled) acting.emplace_back("aerodynamic");
  ReportSection sec{"propagation", "Propagation", {}};
  const double E0 = s.energy0;
  std::vector<std::pair<std::string, std::string>> items{
      {"initial attitude frame", AttitudeFrameName(o.frame)},
      {"disturbances", acting.empty() ? std::string("none") : JoinText(acting, ", ")},
      {"span", fmt::format("{} to {}", Q(s.t_start, "s"), Q(s.t_end, "s"))},
      {"RK4 steps", fmt::format("{} (step <= {})", s.steps, Q(o.step, "s"))},
      {"initial rate w_IB_B", Vec(s.initial.w_IB_B, "rad/s")},
      {"final roll, pitch, yaw (3-2-1, B to LVLH)",
       Vec(kDegPerRad * s.final_row.euler_321_BL, "deg")},
      {"final rate w_IB_B", Vec(s.final.w_IB_B, "rad/s")},
      {"final rate relative to LVLH w_LB_B", Vec(s.final_row.w_LB_B, "rad/s")},
      {"max |w_IB_B|", Q(s.max_rate, "rad/s")},
      {"max momentum drift |H_I - H_I(0)|",
       fmt::format("{} (|H_I(0)| = {})", Q(s.max_momentum_drift, "N m s"),
                   Q(s.H0_I.norm(), "N m s"))},
      {"max kinetic energy drift",
       fmt::format("{} (E(0) = {})", Q(s.max_energy_drift, "J"), Q(E0, "J"))},
  };
  sec.blocks.push_back(ReportKeyValues{std::move(items)});
  d.sections.push_back(std::move(sec));
  return d;
}

}  // namespace acsroute
