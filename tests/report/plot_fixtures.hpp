#pragma once
// Plot and document fixtures shared by the report tests (svg_plot_test, report_test).

#include <cmath>
#include <cstddef>
#include <string>

#include "acsroute/report/svg_plot.hpp"

namespace acsroute::report_test {

/// Number of occurrences (overlapping ones counted) of `what` in `s`.
inline std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

/// A wheel-torque-like time series of n points (0.1 s apart, amplitude 5e-4 N m) with a ±1e-3
/// N m limit.
inline Plot TimePlot(std::size_t n) {
  Plot p;
  p.id = "torque";
  p.title = "Wheel torque";
  p.x_label = "time t [s]";
  p.y_label = "torque [N m]";
  PlotSeries s{"wheel 1", {}, {}, false, ""};
  for (std::size_t i = 0; i < n; ++i) {
    s.x.push_back(0.1 * i);
    s.y.push_back(5e-4 * std::sin(0.01 * i));
  }
  p.series.push_back(s);
  p.limits.push_back({1e-3, "±limit 1e-3 N m", false, true});
  return p;
}

}  // namespace acsroute::report_test
