#include "acsroute/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <system_error>

#include "acsroute/io/atomic_file.hpp"
#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

constexpr const char* kLimitColour = "#d62728";
// Tableau-10 without its red, which is reserved for limit lines.
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b",
                                    "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);
constexpr std::size_t kMaxPointsPerSeries = 2000;

// Average advance of a character of the 11 px sans-serif used for labels, for layout only
// (DejaVu Sans digits are 0.64 em; a little generous so that text never overlaps).
constexpr double kCharWidth11 = 6.6;

std::string TrimZeros(std::string s) {
  if (s.find('.') == std::string::npos) return s;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// "1.2340e-05" -> "1.234e-5" (mantissa trimmed, exponent unpadded, no '+').
std::string CleanScientific(const std::string& s, bool trim_mantissa) {
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e);
  if (trim_mantissa) mant = TrimZeros(mant);
  const int exp = std::stoi(s.substr(e + 1));
  return fmt::format("{}e{}", mant, exp);
}

bool Finite(double v) { return std::isfinite(v); }

// An SVG coordinate to 0.1 px (finer is invisible), written as tenths by integer formatting:
// the polyline points dominate the rendering time and this is ~5x faster than "{:.1f}".
void AppendCoord(std::string* o, double v) {
  long tenths = std::lround(v * 10.0);
  if (tenths < 0) {
    *o += '-';
    tenths = -tenths;
  }
  *o += fmt::format_int(tenths / 10).c_str();
  if (const long frac = tenths % 10) {
    *o += '.';
    *o += static_cast<char>('0' + frac);
  }
}

std::string Coord(double v) {
  std::string s;
  AppendCoord(&s, v);
  return s;
}

// Identifier safe for a file stem and an HTML id: lower-case letters, digits and '-'.
std::string SanitizeId(const std::string& id) {
  std::string out;
  for (char c : id) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out;
}

// Plot ids of a document in order: sanitized, "plot-N" where empty; duplicates throw.
std::vector<std::string> PlotIds(const ReportDocument& doc) {
  std::vector<std::string> ids;
  std::set<std::string> seen;
  for (const ReportSection& s : doc.sections)
    for (const ReportBlock& b : s.blocks)
      if (const Plot* p = std::get_if<Plot>(&b)) {
        std::string id = SanitizeId(p->id);
        if (id.empty()) id = fmt::format("plot-{}", ids.size() + 1);
        if (!seen.insert(id).second)
          throw std::invalid_argument(
              fmt::format("report: two plots have the id '{}': plot ids must be unique", id));
        ids.push_back(id);
      }
  return ids;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!Finite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool Empty() const { return !(lo <= hi); }
};

// Widens a degenerate range so that it has a positive span around its value.
void Widen(Range* r) {
  if (r->Empty()) {
    r->lo = 0.0;
    r->hi = 1.0;
  } else if (r->hi - r->lo <= 1e-12 * std::max(std::abs(r->lo), std::abs(r->hi))) {
    const double pad = r->lo == 0.0 ? 1.0 : 0.1 * std::abs(r->lo);
    r->lo -= pad;
    r->hi += pad;
  }
}

double TickStep(const std::vector<double>& ticks) {
  return ticks.size() >= 2 ? ticks[1] - ticks[0] : 1.0;
}

// A series' colour: its own when it names one made of safe characters (it goes into an
// attribute), else the palette's.
std::string SeriesColour(const Plot& plot, std::size_t i) {
  const std::string& c = plot.series[i].colour;
  const bool safe = !c.empty() && std::all_of(c.begin(), c.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '#';
  });
  return safe ? c : kPalette[i % kPaletteSize];
}

struct LegendItem {
  std::string label, colour;
  bool dashed;
};

}  // namespace

const char* PaletteColour(std::size_t i) { return kPalette[i % kPaletteSize]; }

const char* StatusClass(ReportStatus status) {
  switch (status) {
    case ReportStatus::kOk:
      return "ok";
    case ReportStatus::kWarn:
      return "warn";
    case ReportStatus::kFail:
      return "fail";
    case ReportStatus::kNone:
      break;
  }
  return "";
}

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string EscapeMarkdown(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '\\':
      case '`':
      case '*':
      case '_':
      case '[':
      case ']':
      case '<':
      case '>':
      case '|':
        out += '\\';
        out += c;
        break;
      case '\n':
      case '\r':
        out += ' ';
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string FormatNumber(double value, int significant) {
  significant = std::clamp(significant, 1, 17);
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "∞" : "-∞";
  if (value == 0.0) return "0";
  const double a = std::abs(value);
  if (a >= 1e-3 && a < 1e6) {
    const int decimals = std::max(0, significant - 1 - static_cast<int>(std::floor(std::log10(a))));
    return TrimZeros(fmt::format("{:.{}f}", value, decimals));
  }
  return CleanScientific(fmt::format("{:.{}e}", value, significant - 1), true);
}

std::string FormatQuantity(double value, std::string_view unit, int significant) {
  std::string s = FormatNumber(value, significant);
  if (!unit.empty()) {
    s += ' ';
    s += unit;
  }
  return s;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!Finite(lo) || !Finite(hi) || !(hi > lo)) return {lo};
  target = std::max(target, 2);
  const double raw = (hi - lo) / (target - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
  // A relative 1e-9 of slack keeps end ticks that rounding puts a hair outside the range.
  const double k0 = std::ceil(lo / step - 1e-9);
  const double k1 = std::floor(hi / step + 1e-9);
  std::vector<double> ticks;
  for (double k = k0; k <= k1; k += 1.0) ticks.push_back(k * step);
  return ticks;
}

std::vector<std::string> FormatTicks(const std::vector<double>& ticks, double step) {
  double maxabs = 0.0;
  for (double t : ticks) maxabs = std::max(maxabs, std::abs(t));
  step = std::abs(step);
  std::vector<std::string> out;
  out.reserve(ticks.size());
  // Steps are 1, 2 or 5 times 10^e; the 1e-9 guards log10(1e-3) = -2.9999999999999996.
  const int e_step = step > 0 ? static_cast<int>(std::floor(std::log10(step) + 1e-9)) : 0;
  const bool fixed = step >= 1e-3 * (1 - 1e-9) && maxabs < 1e6;
  const int e_max = maxabs > 0 ? static_cast<int>(std::floor(std::log10(maxabs) + 1e-9)) : 0;
  for (double t : ticks) {
    if (t == 0.0 || std::abs(t) < 1e-9 * step) {
      out.push_back("0");
    } else if (fixed) {
      out.push_back(fmt::format("{:.{}f}", t, std::max(0, -e_step)));
    } else {
      out.push_back(CleanScientific(fmt::format("{:.{}e}", t, std::max(0, e_max - e_step)), true));
    }
  }
  return out;
}

std::vector<std::size_t> DecimateMinMax(const std::vector<double>& x, const std::vector<double>& y,
                                        std::size_t max_points) {
  max_points = std::max<std::size_t>(max_points, 8);
  const std::size_t n = std::min(x.size(), y.size());
  // Runs of consecutive finite points.
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // [begin, end)
  std::size_t finite = 0;
  for (std::size_t i = 0; i < n;) {
    while (i < n && !(Finite(x[i]) && Finite(y[i]))) ++i;
    const std::size_t b = i;
    while (i < n && Finite(x[i]) && Finite(y[i])) ++i;
    if (i > b) {
      runs.emplace_back(b, i);
      finite += i - b;
    }
  }
  std::vector<std::size_t> keep;
  if (finite <= max_points) {
    keep.reserve(finite);
    for (const auto& [b, e] : runs)
      for (std::size_t i = b; i < e; ++i) keep.push_back(i);
    return keep;
  }
  keep.reserve(max_points + 2 * runs.size());
  for (const auto& [b, e] : runs) {
    const std::size_t len = e - b;
    // The run's share of the budget, two points (min and max) per bucket.
    const std::size_t budget = std::max<std::size_t>(2, max_points * len / finite);
    if (len <= budget) {
      for (std::size_t i = b; i < e; ++i) keep.push_back(i);
      continue;
    }
    const std::size_t buckets = std::max<std::size_t>(1, budget / 2);
    std::size_t last = std::numeric_limits<std::size_t>::max();
    auto push = [&](std::size_t i) {
      if (i != last) keep.push_back(i);
      last = i;
    };
    push(b);
    for (std::size_t k = 0; k < buckets; ++k) {
      const std::size_t lo = b + len * k / buckets, hi = b + len * (k + 1) / buckets;
      std::size_t imin = lo, imax = lo;
      for (std::size_t i = lo; i < hi; ++i) {
        if (y[i] < y[imin]) imin = i;
        if (y[i] > y[imax]) imax = i;
      }
      push(std::min(imin, imax));
      push(std::max(imin, imax));
    }
    push(e - 1);
  }
  return keep;
}

namespace {

std::string RenderSvgImpl(const Plot& plot, bool standalone) {
  const double W = std::max(plot.width, 200);
  const bool log_y = plot.log_y && !plot.map;
  auto usable = [&](double x, double y) { return Finite(x) && Finite(y) && (!log_y || y > 0); };

  // Data and limit ranges.
  Range xr, yr;
  std::size_t n_points = 0;
  for (const PlotSeries& s : plot.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i)
      if (usable(s.x[i], s.y[i])) {
        xr.Add(s.x[i]);
        yr.Add(s.y[i]);
        ++n_points;
      }
  }
  // Limits far beyond the data (Plot::limit_zoom) are noted instead of fitted into the range.
  const double data_peak = yr.Empty() ? 0.0 : std::max(std::abs(yr.lo), std::abs(yr.hi));
  auto off_scale = [&](const PlotLimit& l) {
    return plot.limit_zoom > 0 && !log_y && !l.vertical && data_peak > 0 &&
           std::abs(l.value) > plot.limit_zoom * data_peak;
  };
  for (const PlotLimit& l : plot.limits) {
    if (!Finite(l.value) || off_scale(l)) continue;
    Range& r = l.vertical ? xr : yr;
    if (!l.vertical && log_y) {
      if (l.value > 0) r.Add(l.value);
      continue;
    }
    r.Add(l.value);
    if (l.symmetric) r.Add(-l.value);
  }

  // Legend entries (series with a name), laid out in rows under the title.
  std::vector<LegendItem> legend;
  for (std::size_t i = 0; i < plot.series.size(); ++i)
    if (!plot.series[i].name.empty())
      legend.push_back({plot.series[i].name, SeriesColour(plot, i), plot.series[i].dashed});
  const double legend_left = 16, legend_right = W - 16, legend_row_h = 16;
  struct Placed {
    double x, y;
    std::size_t item;
  };
  std::vector<Placed> placed;
  const double title_h = plot.title.empty() ? 10 : 30;
  double lx = legend_left, ly = title_h + 6;
  for (std::size_t i = 0; i < legend.size(); ++i) {
    const double w = 22 + kCharWidth11 * legend[i].label.size() + 14;
    if (lx > legend_left && lx + w > legend_right) {
      lx = legend_left;
      ly += legend_row_h;
    }
    placed.push_back({lx, ly, i});
    lx += w;
  }
  const double legend_h = legend.empty() ? 0 : ly - title_h + legend_row_h;

  // Axis ranges and ticks.
  std::vector<double> xticks, yticks;
  std::vector<std::string> xlabels, ylabels;
  double x0, x1, y0, y1;  // drawn ranges (log10 of y when log_y)
  double plot_h = std::max(plot.height, 160) - title_h - legend_h - 50;
  plot_h = std::max(plot_h, 120.0);
  if (log_y) {
    Range lr;
    if (!yr.Empty()) {
      lr.Add(std::log10(yr.lo));
      lr.Add(std::log10(yr.hi));
    }
    if (lr.Empty()) lr = {0.0, 1.0};
    y0 = std::floor(lr.lo);
    y1 = std::ceil(lr.hi);
    if (y1 <= y0) y1 = y0 + 1;
    const int decades = static_cast<int>(y1 - y0);
    const int every = std::max(1, (decades + 7) / 8);
    for (int k = static_cast<int>(y0); k <= static_cast<int>(y1); ++k) {
      if ((k - static_cast<int>(y0)) % every) continue;
      yticks.push_back(k);
      ylabels.push_back(FormatNumber(std::pow(10.0, k), 1));
      if (decades <= 2 && k < y1)
        for (double m : {2.0, 5.0}) {
          yticks.push_back(k + std::log10(m));
          ylabels.push_back(FormatNumber(m * std::pow(10.0, k), 1));
        }
    }
  } else {
    Widen(&yr);
    if (plot.map) {
      const double pad = 0.05 * (yr.hi - yr.lo);
      y0 = yr.lo - pad;
      y1 = yr.hi + pad;
    } else {
      // 3% headroom, then out to the enclosing ticks so the frame sits on round numbers.
      const double pad = 0.03 * (yr.hi - yr.lo);
      const std::vector<double> t = NiceTicks(yr.lo - pad, yr.hi + pad);
      const double step = TickStep(t);
      y0 = std::floor((yr.lo - pad) / step + 1e-9) * step;
      y1 = std::ceil((yr.hi + pad) / step - 1e-9) * step;
      // Data of one sign (a displacement, a magnitude) keeps zero as the frame's edge.
      if (yr.lo >= 0 && y0 < 0) y0 = 0;
      if (yr.hi <= 0 && y1 > 0) y1 = 0;
    }
  }
  Widen(&xr);
  x0 = xr.lo;
  x1 = xr.hi;
  if (plot.map) {
    const double pad = 0.05 * (x1 - x0);
    x0 -= pad;
    x1 += pad;
  }

  // Left margin from the widest y tick label (computed from a provisional tick set; the map
  // adjustment below only changes the number of ticks, not their format width much).
  auto y_ticks_linear = [&]() {
    yticks = NiceTicks(y0, y1, std::max(3, static_cast<int>(plot_h / 45)));
    ylabels = FormatTicks(yticks, TickStep(yticks));
  };
  if (!log_y) y_ticks_linear();
  std::size_t widest = 1;
  for (const std::string& s : ylabels) widest = std::max(widest, s.size());
  const double left = 22 + kCharWidth11 * widest + 8, right = 18;
  const double plot_w = W - left - right;

  if (plot.map) {
    // Equal-ish scaling: screen units per degree of latitude = per degree of longitude divided
    // by cos(mean latitude). Fit the height to the aspect within 200..560 px of SVG height,
    // widening the other axis where the height had to be clamped.
    const double mid_lat = 0.5 * (y0 + y1) * kPi / 180.0;
    const double kx = std::max(0.1, std::cos(mid_lat));
    const double want = plot_w * (y1 - y0) / ((x1 - x0) * kx);
    const double chrome = title_h + legend_h + 50;
    const double h_min = std::max(200.0 - chrome, 100.0), h_max = 560.0 - chrome;
    plot_h = std::clamp(want, h_min, h_max);
    if (want > h_max) {
      const double span = (y1 - y0) * plot_w / (plot_h * kx), mid = 0.5 * (x0 + x1);
      x0 = mid - 0.5 * span;
      x1 = mid + 0.5 * span;
    } else if (want < h_min) {
      const double span = plot_h * (x1 - x0) * kx / plot_w, mid = 0.5 * (y0 + y1);
      y0 = mid - 0.5 * span;
      y1 = mid + 0.5 * span;
    }
    y_ticks_linear();
  }
  xticks = NiceTicks(x0, x1, std::max(3, static_cast<int>(plot_w / 90)));
  xlabels = FormatTicks(xticks, TickStep(xticks));

  const double top = title_h + legend_h + 6;
  const double H = top + plot_h + 44;
  auto sx = [&](double x) { return left + (x - x0) / (x1 - x0) * plot_w; };
  auto sy = [&](double y) {
    const double v = log_y ? std::log10(y) : y;
    return top + plot_h - (v - y0) / (y1 - y0) * plot_h;
  };
  auto sy_raw = [&](double v) { return top + plot_h - (v - y0) / (y1 - y0) * plot_h; };

  std::string o;
  o.reserve(4096 + 16 * n_points);
  o += fmt::format(
      "<svg {}viewBox=\"0 0 {} {}\" width=\"{}\" height=\"{}\" role=\"img\" "
      "aria-label=\"{}\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" "
      "font-size=\"11\">\n",
      standalone ? "xmlns=\"http://www.w3.org/2000/svg\" " : "", W, Coord(H), W, Coord(H),
      EscapeHtml(plot.title));
  o += fmt::format("<title>{}</title>\n", EscapeHtml(plot.title));
  o += fmt::format("<rect x=\"0\" y=\"0\" width=\"{}\" height=\"{}\" fill=\"#ffffff\"/>\n", W,
                   Coord(H));
  if (!plot.title.empty())
    o += fmt::format(
        "<text x=\"{}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\" "
        "font-weight=\"bold\">{}</text>\n",
        Coord(W / 2), EscapeHtml(plot.title));
  for (const Placed& p : placed) {
    const LegendItem& it = legend[p.item];
    o += fmt::format(
        "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"2\"{}/>\n",
        Coord(p.x), Coord(p.y + 6), Coord(p.x + 18), Coord(p.y + 6), it.colour,
        it.dashed ? " stroke-dasharray=\"5 3\"" : "");
    o += fmt::format("<text x=\"{}\" y=\"{}\">{}</text>\n", Coord(p.x + 22), Coord(p.y + 10),
                     EscapeHtml(it.label));
  }

  // Grid, frame, ticks.
  o += "<g stroke=\"#e3e6ea\" stroke-width=\"1\">\n";
  for (double t : xticks)
    o += fmt::format("<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\"/>\n", Coord(sx(t)),
                     Coord(top), Coord(top + plot_h));
  for (double t : yticks)
    o += fmt::format("<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\"/>\n", Coord(sy_raw(t)),
                     Coord(left), Coord(left + plot_w));
  o += "</g>\n";
  o += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#57606a\"/>\n",
      Coord(left), Coord(top), Coord(plot_w), Coord(plot_h));
  o += "<g fill=\"#1f2328\">\n";
  for (std::size_t i = 0; i < xticks.size(); ++i)
    o += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n",
                     Coord(sx(xticks[i])), Coord(top + plot_h + 15), EscapeHtml(xlabels[i]));
  for (std::size_t i = 0; i < yticks.size(); ++i)
    o += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>\n", Coord(left - 5),
                     Coord(sy_raw(yticks[i]) + 4), EscapeHtml(ylabels[i]));
  o += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">{}</text>\n",
                   Coord(left + plot_w / 2), Coord(top + plot_h + 34), EscapeHtml(plot.x_label));
  o += fmt::format(
      "<text x=\"14\" y=\"{0}\" text-anchor=\"middle\" font-size=\"12\" "
      "transform=\"rotate(-90 14 {0})\">{1}</text>\n",
      Coord(top + plot_h / 2), EscapeHtml(plot.y_label));
  o += "</g>\n";

  // Series: one polyline per run of finite points, dots for runs of one point.
  for (std::size_t si = 0; si < plot.series.size(); ++si) {
    const PlotSeries& s = plot.series[si];
    const std::string colour = SeriesColour(plot, si);
    std::vector<double> yy = s.y;
    if (log_y)
      for (double& v : yy)
        if (!(v > 0)) v = NAN;
    const std::vector<std::size_t> keep = DecimateMinMax(s.x, yy, kMaxPointsPerSeries);
    std::size_t i = 0;
    while (i < keep.size()) {
      // A run continues while the kept indices are consecutive in the finite-run sense: the
      // decimator only skips finite points inside a run, so a gap shows as a non-finite point
      // between two kept indices.
      std::size_t j = i + 1;
      while (j < keep.size()) {
        bool gap = false;
        for (std::size_t k = keep[j - 1] + 1; k < keep[j] && !gap; ++k)
          gap = !(Finite(s.x[k]) && Finite(yy[k]));
        if (gap) break;
        ++j;
      }
      if (j - i == 1) {
        o += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"2.5\" fill=\"{}\"/>\n",
                         Coord(sx(s.x[keep[i]])), Coord(sy(yy[keep[i]])), colour);
      } else {
        o += fmt::format(
            "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" "
            "stroke-linejoin=\"round\"{} points=\"",
            colour, s.dashed ? " stroke-dasharray=\"5 3\"" : "");
        for (std::size_t k = i; k < j; ++k) {
          if (k > i) o += ' ';
          AppendCoord(&o, sx(s.x[keep[k]]));
          o += ',';
          AppendCoord(&o, sy(yy[keep[k]]));
        }
        o += "\"/>\n";
      }
      i = j;
    }
  }

  // Limits last, so they stay visible over the data.
  int notes = 0;
  for (const PlotLimit& l : plot.limits) {
    if (!Finite(l.value)) continue;
    if (off_scale(l)) {
      const bool down = l.value < 0 && !l.symmetric;
      o += fmt::format(
          "<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"{}\" stroke=\"#ffffff\" "
          "stroke-width=\"3\" paint-order=\"stroke\">{} {} - off scale, {}x the largest "
          "value</text>\n",
          Coord(left + plot_w - 4), Coord(top + 13 + 14 * notes++), kLimitColour, down ? "▼" : "▲",
          EscapeHtml(l.label), EscapeHtml(FormatNumber(std::abs(l.value) / data_peak, 2)));
      continue;
    }
    std::vector<double> values{l.value};
    if (l.symmetric && l.value != 0.0) values.push_back(-l.value);
    for (std::size_t k = 0; k < values.size(); ++k) {
      const double v = values[k];
      if (!l.vertical && log_y && !(v > 0)) continue;
      const bool first = k == 0;
      if (l.vertical) {
        const double x = sx(v);
        o += fmt::format(
            "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"{3}\" "
            "stroke-width=\"1.3\" stroke-dasharray=\"6 4\"/>\n",
            Coord(x), Coord(top), Coord(top + plot_h), kLimitColour);
        if (first && !l.label.empty())
          o += fmt::format(
              "<text x=\"{}\" y=\"{}\" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"3\" "
              "paint-order=\"stroke\">{}</text>\n",
              Coord(x + 4), Coord(top + 12), kLimitColour, EscapeHtml(l.label));
      } else {
        const double y = sy(v);
        o += fmt::format(
            "<line x1=\"{1}\" y1=\"{0}\" x2=\"{2}\" y2=\"{0}\" stroke=\"{3}\" "
            "stroke-width=\"1.3\" stroke-dasharray=\"6 4\"/>\n",
            Coord(y), Coord(left), Coord(left + plot_w), kLimitColour);
        if (first && !l.label.empty()) {
          // Above the line, or below it where the line runs along the top of the frame; the
          // mirrored line of a ± pair is not labelled again.
          const bool below = y - 4 < top + 10;
          o += fmt::format(
              "<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"{}\" stroke=\"#ffffff\" "
              "stroke-width=\"3\" paint-order=\"stroke\">{}</text>\n",
              Coord(left + plot_w - 4), Coord(below ? y + 13 : y - 4), kLimitColour,
              EscapeHtml(l.label));
        }
      }
    }
  }

  if (n_points == 0)
    o += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"13\" fill=\"#57606a\">no "
        "data</text>\n",
        Coord(left + plot_w / 2), Coord(top + plot_h / 2));
  o += "</svg>\n";
  return o;
}

constexpr const char* kCss = R"css(
:root { --ok: #1a7f37; --warn: #9a6700; --fail: #cf222e; --muted: #57606a; --line: #d0d7de; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", system-ui, -apple-system, "Segoe UI", Arial, sans-serif;
       color: #1f2328; background: #ffffff; max-width: 1000px; margin: 0 auto;
       padding: 16px 24px 40px; line-height: 1.45; font-size: 15px; }
h1 { font-size: 1.6em; margin: 0.3em 0 0.1em; }
h2 { font-size: 1.25em; border-bottom: 1px solid var(--line); padding-bottom: 0.2em;
     margin-top: 1.8em; }
.subtitle { color: var(--muted); margin-top: 0; }
.verdict, .callout { padding: 0.6em 0.9em; border-radius: 6px; border-left: 6px solid #8c959f;
                     background: #f6f8fa; }
.verdict { font-weight: bold; font-size: 1.05em; }
.ok.verdict, .ok.callout { border-left-color: var(--ok); background: #dafbe1; }
.warn.verdict, .warn.callout { border-left-color: var(--warn); background: #fff8c5; }
.fail.verdict, .fail.callout { border-left-color: var(--fail); background: #ffebe9; }
nav.toc ol { columns: 2; margin: 0.4em 0; }
table { border-collapse: collapse; margin: 0.6em 0 1em; font-size: 0.9em; }
caption { caption-side: top; text-align: left; color: var(--muted); padding-bottom: 0.3em; }
th, td { border: 1px solid var(--line); padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #f6f8fa; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.ok td { background: #f0fff4; }
tr.warn td { background: #fffbe6; }
tr.fail td { background: #ffebe9; }
dl.kv { display: grid; grid-template-columns: max-content auto; gap: 2px 18px; margin: 0.6em 0; }
dl.kv dt { font-weight: bold; }
dl.kv dd { margin: 0; }
figure { margin: 1.2em 0; }
figure svg { width: 100%; max-width: 100%; height: auto; display: block; }
figcaption { color: var(--muted); font-size: 0.9em; margin-top: 0.3em; }
footer { margin-top: 3em; color: var(--muted); font-size: 0.85em; border-top: 1px solid var(--line);
         padding-top: 0.5em; }
@page { size: A4; margin: 14mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 10pt; }
  nav.toc { display: none; }
  h2 { break-after: avoid; page-break-after: avoid; }
  figure, table, .verdict, .callout, dl.kv { break-inside: avoid; page-break-inside: avoid; }
  section#plots figure { break-before: auto; }
  * { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
}
)css";

// Right-align cells that read as numbers (a leading digit, sign or decimal point).
bool LooksNumeric(const std::string& s) {
  if (s.empty() || s.find(',') != std::string::npos) return false;
  const unsigned char c = static_cast<unsigned char>(s[0]);
  return std::isdigit(c) || ((c == '-' || c == '+' || c == '.') && s.size() > 1 &&
                             (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.'));
}

void HtmlBlock(const ReportBlock& block, const std::string& plot_id, std::string* o) {
  if (const auto* p = std::get_if<ReportParagraph>(&block)) {
    if (p->status == ReportStatus::kNone)
      *o += fmt::format("<p>{}</p>\n", EscapeHtml(p->text));
    else
      *o += fmt::format("<p class=\"callout {}\">{}</p>\n", StatusClass(p->status),
                        EscapeHtml(p->text));
  } else if (const auto* kv = std::get_if<ReportKeyValues>(&block)) {
    *o += "<dl class=\"kv\">\n";
    for (const auto& [k, v] : kv->items)
      *o += fmt::format("<dt>{}</dt><dd>{}</dd>\n", EscapeHtml(k), EscapeHtml(v));
    *o += "</dl>\n";
  } else if (const auto* t = std::get_if<ReportTable>(&block)) {
    *o += "<table>\n";
    if (!t->caption.empty()) *o += fmt::format("<caption>{}</caption>\n", EscapeHtml(t->caption));
    *o += "<thead><tr>";
    for (const std::string& h : t->header) *o += fmt::format("<th>{}</th>", EscapeHtml(h));
    *o += "</tr></thead>\n<tbody>\n";
    // A column is right-aligned when every cell in it reads as a number ("-" counts as empty),
    // so that mixed columns (inputs: numbers next to sentences) stay left-aligned.
    std::vector<bool> numeric(t->header.size(), true);
    for (const auto& row : t->rows)
      for (std::size_t c = 0; c < numeric.size(); ++c) {
        const std::string cell = c < row.size() ? row[c] : std::string();
        if (!cell.empty() && cell != "-" && !LooksNumeric(cell)) numeric[c] = false;
      }
    for (std::size_t r = 0; r < t->rows.size(); ++r) {
      const ReportStatus st = r < t->row_status.size() ? t->row_status[r] : ReportStatus::kNone;
      if (st == ReportStatus::kNone)
        *o += "<tr>";
      else
        *o += fmt::format("<tr class=\"{}\">", StatusClass(st));
      for (std::size_t c = 0; c < t->rows[r].size(); ++c)
        *o += c < numeric.size() && numeric[c]
                  ? fmt::format("<td class=\"num\">{}</td>", EscapeHtml(t->rows[r][c]))
                  : fmt::format("<td>{}</td>", EscapeHtml(t->rows[r][c]));
      *o += "</tr>\n";
    }
    *o += "</tbody>\n</table>\n";
  } else if (const auto* plot = std::get_if<Plot>(&block)) {
    *o += fmt::format("<figure id=\"fig-{}\">\n", plot_id);
    *o += RenderSvgImpl(*plot, false);
    if (!plot->caption.empty())
      *o += fmt::format("<figcaption>{}</figcaption>\n", EscapeHtml(plot->caption));
    *o += "</figure>\n";
  }
}

std::string MarkdownStatusWord(ReportStatus s) {
  switch (s) {
    case ReportStatus::kOk:
      return "OK";
    case ReportStatus::kWarn:
      return "WARNING";
    case ReportStatus::kFail:
      return "FAIL";
    case ReportStatus::kNone:
      break;
  }
  return "";
}

}  // namespace

std::string RenderSvg(const Plot& plot) { return RenderSvgImpl(plot, true); }

std::string RenderHtml(const ReportDocument& doc) {
  const std::vector<std::string> ids = PlotIds(doc);
  std::string o;
  o.reserve(1 << 16);
  o += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n";
  o += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n";
  o += fmt::format("<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n", EscapeHtml(doc.title),
                   kCss);
  o += fmt::format("<header>\n<h1>{}</h1>\n", EscapeHtml(doc.title));
  if (!doc.subtitle.empty())
    o += fmt::format("<p class=\"subtitle\">{}</p>\n", EscapeHtml(doc.subtitle));
  if (!doc.verdict.empty())
    o += fmt::format("<p class=\"verdict {}\" id=\"verdict\">{}</p>\n",
                     StatusClass(doc.verdict_status), EscapeHtml(doc.verdict));
  o += "</header>\n";
  if (!doc.sections.empty()) {
    o += "<nav class=\"toc\">\n<ol>\n";
    for (const ReportSection& s : doc.sections)
      o +=
          fmt::format("<li><a href=\"#{}\">{}</a></li>\n", EscapeHtml(s.id), EscapeHtml(s.heading));
    o += "</ol>\n</nav>\n";
  }
  o += "<main>\n";
  std::size_t plot_index = 0;
  for (const ReportSection& s : doc.sections) {
    o += fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n", EscapeHtml(s.id), EscapeHtml(s.heading));
    for (const ReportBlock& b : s.blocks) {
      const bool is_plot = std::holds_alternative<Plot>(b);
      HtmlBlock(b, is_plot ? ids[plot_index] : std::string(), &o);
      if (is_plot) ++plot_index;
    }
    o += "</section>\n";
  }
  o += "</main>\n";
  if (!doc.footer.empty()) o += fmt::format("<footer>{}</footer>\n", EscapeHtml(doc.footer));
  o += "</body>\n</html>\n";
  return o;
}

std::string RenderMarkdown(const ReportDocument& doc, const std::filesystem::path& svg_dir,
                           const std::string& link_prefix) {
  const std::vector<std::string> ids = PlotIds(doc);
  if (!ids.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(svg_dir, ec);
    if (ec || !std::filesystem::is_directory(svg_dir))
      throw std::runtime_error(fmt::format("{}: cannot create the plot directory: {}",
                                           svg_dir.string(),
                                           ec ? ec.message() : std::string("not a directory")));
  }
  std::string o = fmt::format("# {}\n\n", EscapeMarkdown(doc.title));
  if (!doc.subtitle.empty()) o += fmt::format("{}\n\n", EscapeMarkdown(doc.subtitle));
  if (!doc.verdict.empty()) {
    const std::string word = MarkdownStatusWord(doc.verdict_status);
    o += fmt::format("> **Verdict{}:** {}\n\n", word.empty() ? "" : " (" + word + ")",
                     EscapeMarkdown(doc.verdict));
  }
  if (!doc.sections.empty()) {
    o += "Contents:";
    for (std::size_t i = 0; i < doc.sections.size(); ++i)
      o += fmt::format("{} [{}](#{})", i ? "," : "", EscapeMarkdown(doc.sections[i].heading),
                       doc.sections[i].id);
    o += "\n\n";
  }
  std::size_t plot_index = 0;
  for (const ReportSection& s : doc.sections) {
    // An explicit anchor: renderers derive heading ids differently, the report's ids are stable.
    o += fmt::format("<a id=\"{}\"></a>\n\n## {}\n\n", EscapeHtml(s.id), EscapeMarkdown(s.heading));
    for (const ReportBlock& b : s.blocks) {
      if (const auto* p = std::get_if<ReportParagraph>(&b)) {
        const std::string word = MarkdownStatusWord(p->status);
        o += fmt::format("{}{}\n\n", word.empty() ? "" : "**" + word + ":** ",
                         EscapeMarkdown(p->text));
      } else if (const auto* kv = std::get_if<ReportKeyValues>(&b)) {
        for (const auto& [k, v] : kv->items)
          o += fmt::format("- **{}:** {}\n", EscapeMarkdown(k), EscapeMarkdown(v));
        o += "\n";
      } else if (const auto* t = std::get_if<ReportTable>(&b)) {
        if (!t->caption.empty()) o += fmt::format("*{}*\n\n", EscapeMarkdown(t->caption));
        o += "|";
        for (const std::string& h : t->header) o += fmt::format(" {} |", EscapeMarkdown(h));
        o += "\n|";
        for (std::size_t c = 0; c < t->header.size(); ++c) o += " --- |";
        o += "\n";
        for (const auto& row : t->rows) {
          o += "|";
          for (std::size_t c = 0; c < t->header.size(); ++c)
            o += fmt::format(" {} |", c < row.size() ? EscapeMarkdown(row[c]) : std::string());
          o += "\n";
        }
        o += "\n";
      } else if (const auto* plot = std::get_if<Plot>(&b)) {
        const std::string& id = ids[plot_index++];
        const std::string file = id + ".svg";
        WriteFileAtomic(svg_dir / file, RenderSvg(*plot));
        o += fmt::format("![{}]({}{})\n\n", EscapeMarkdown(plot->title), link_prefix, file);
        if (!plot->caption.empty()) o += fmt::format("*{}*\n\n", EscapeMarkdown(plot->caption));
      }
    }
  }
  if (!doc.footer.empty()) o += fmt::format("---\n\n{}\n", EscapeMarkdown(doc.footer));
  return o;
}

void WriteHtmlReport(const ReportDocument& doc, const std::filesystem::path& path) {
  WriteFileAtomic(path, RenderHtml(doc));
}

std::filesystem::path WriteMarkdownReport(const ReportDocument& doc,
                                          const std::filesystem::path& md_path) {
  const std::string dir_name = md_path.stem().string() + "-plots";
  const std::filesystem::path svg_dir = md_path.parent_path() / dir_name;
  WriteFileAtomic(md_path, RenderMarkdown(doc, svg_dir, dir_name + "/"));
  return svg_dir;
}

}  // namespace acsroute
