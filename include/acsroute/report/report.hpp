#pragma once
/// @file report.hpp
/// Generic report document and its renderers (issue 6, "Reports"): a ReportDocument of ordered
/// sections made of paragraphs, key-value lists, tables and plots, rendered either as one
/// self-contained HTML5 page (inline CSS with print rules, inline SVG plots, no scripts, no
/// external URLs) or as Markdown with one SVG file per plot beside it. Both renderings come from
/// the same document, so they always show the same numbers. The plot renderer is a small SVG
/// line-plot writer (1-2-5 ticks, legend, dashed red limit lines, lon/lat map mode, log-y) that
/// skips non-finite values and decimates long series keeping spikes. Nothing here knows about
/// satellites: feasibility_report.hpp assembles the acsroute report from a pipeline result.
/// Layer: io/report. docs/reports.md describes the report a reader gets.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace acsroute {

/// Status class of a verdict, paragraph or table row; rendered as the CSS class "ok", "warn",
/// "fail" (green, amber, red) and as a word in Markdown. kNone: not coloured.
enum class ReportStatus { kNone, kOk, kWarn, kFail };

/// "", "ok", "warn", "fail".
const char* StatusClass(ReportStatus status);

/// The i-th colour of the plot palette (Tableau 10 without red, which marks limits), cycling;
/// series without their own colour take PaletteColour(series index).
const char* PaletteColour(std::size_t i);

/// One line series of a plot: y(x) in the plot's units. Non-finite points are gaps.
struct PlotSeries {
  std::string name;  ///< legend entry (may be empty: no legend entry)
  std::vector<double> x, y;
  bool dashed = false;
  std::string colour;  ///< CSS colour ("#1f77b4"); empty: the palette's for the series' index
};

/// A limit drawn as a red dashed line across the plot, with its label at the line's end.
struct PlotLimit {
  double value = 0.0;      ///< in the axis' unit
  std::string label;       ///< e.g. "limit 1e-3 N m"
  bool vertical = false;   ///< a line x = value (else y = value)
  bool symmetric = false;  ///< also draw the line at -value (a ± bound)
};

/// A line plot. Axis labels carry their units, e.g. "time t [s]", "torque [N m]".
struct Plot {
  std::string id;  ///< stable name [a-z0-9-]; file stem of the Markdown SVG ("plot-N" if empty)
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotLimit> limits;
  /// Map mode for ground tracks: x = longitude [deg], y = latitude [deg], scaled so that a
  /// degree of longitude is cos(mean latitude) of a degree of latitude on screen.
  bool map = false;
  bool log_y = false;  ///< logarithmic y axis (values <= 0 are skipped like NaN)
  /// 0: every limit is inside the drawn range. > 0 (linear y only): a horizontal limit farther
  /// from zero than limit_zoom times the data's largest |y| does not squash the data into a
  /// flat line; the range fits the data and the limit is noted at the frame's top edge
  /// ("▲ label - off scale, N x the largest value"), so small errors stay readable.
  double limit_zoom = 0.0;
  std::string caption;  ///< how to read the plot (one or two sentences)
  int width = 760;      ///< [px] of the SVG viewBox
  int height = 340;     ///< [px]; map mode recomputes it from the aspect (200..560)
};

struct ReportParagraph {
  std::string text;
  ReportStatus status = ReportStatus::kNone;  ///< a coloured call-out when not kNone
};

struct ReportKeyValues {
  std::vector<std::pair<std::string, std::string>> items;  ///< (key, formatted value)
};

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  ///< each as long as header
  std::vector<ReportStatus> row_status;        ///< empty, or one per row (pass/fail colouring)
};

using ReportBlock = std::variant<ReportParagraph, ReportKeyValues, ReportTable, Plot>;

struct ReportSection {
  std::string id;  ///< stable anchor, e.g. "summary"
  std::string heading;
  std::vector<ReportBlock> blocks;
};

struct ReportDocument {
  std::string title, subtitle;
  std::string verdict;  ///< one sentence shown under the title
  ReportStatus verdict_status = ReportStatus::kNone;
  std::vector<ReportSection> sections;
  std::string footer;  ///< e.g. "acsroute 0.1.0, scenario file ..."
};

/// Escapes & < > " ' for HTML/SVG text and attribute values.
std::string EscapeHtml(std::string_view text);

/// Escapes text for a Markdown paragraph or table cell: backslash, `*_[]<>` and backticks are
/// backslash-escaped, '|' becomes "\|" and newlines become spaces (a cell is one line).
std::string EscapeMarkdown(std::string_view text);

/// A number for humans with `significant` digits (1..17): fixed notation for 1e-3 <= |v| < 1e6
/// ("0.01234", "1234", "6.378e+06" is never produced), otherwise "1.234e-5" (no exponent
/// padding); trailing zeros trimmed; "0" for zero, "n/a" for NaN, "∞"/"-∞" for infinities.
std::string FormatNumber(double value, int significant = 4);
/// FormatNumber(value) followed by a space and the unit (no space when unit is empty).
std::string FormatQuantity(double value, std::string_view unit, int significant = 4);

/// Tick values for an axis over [lo, hi] (lo <= hi, both finite): multiples k * step of a
/// 1-2-5 step (1, 2, 5 times a power of ten) giving about `target` ticks (>= 2) inside the
/// range, ticks exactly 0 where the range contains 0. lo == hi gives the single tick lo.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

/// Tick labels for ticks with spacing `step`: fixed notation with as many decimals as the step
/// needs where 1e-3 <= step and max |tick| < 1e6, otherwise scientific with the mantissa digits
/// the step needs, trailing zeros trimmed ("2.5e-4", "3e-4"); "0" for a zero tick.
std::vector<std::string> FormatTicks(const std::vector<double>& ticks, double step);

/// Indices of the points of (x, y) kept for drawing: all finite points when there are at most
/// `max_points`, else, per run of consecutive finite points, buckets of consecutive indices
/// each represented by its minimum and maximum y (in index order), so spikes survive; a run's
/// first and last points are always kept. Non-finite points are never returned. At most about
/// max_points indices (>= 8) are returned.
std::vector<std::size_t> DecimateMinMax(const std::vector<double>& x, const std::vector<double>& y,
                                        std::size_t max_points = 2000);

/// Renders a plot as a standalone SVG document (with the SVG namespace, for files and <img>).
/// Robust to empty series (a "no data" note), single points (drawn as dots), constant data,
/// non-finite values (gaps; "nan"/"inf" never appear in the output) and long series (at most
/// ~2000 points each, see DecimateMinMax). Limits are inside the drawn range, except those
/// Plot::limit_zoom moves off scale.
std::string RenderSvg(const Plot& plot);

/// The whole document as one self-contained HTML5 page: inline CSS (screen and @media print),
/// inline SVG plots, a table of contents, no scripts and no external references. The markup is
/// also well-formed XML (polyglot), which the tests check with a strict parser.
std::string RenderHtml(const ReportDocument& doc);

/// The document as Markdown (GitHub-flavoured tables). Each plot is written with RenderSvg to
/// `svg_dir / (plot id + ".svg")` (the directory is created as needed, files written
/// atomically) and linked as `link_prefix + plot id + ".svg"`; link_prefix is the path of
/// svg_dir relative to the Markdown file, ending in '/' (or empty when they are the same
/// directory). Throws std::runtime_error naming the path if a file cannot be written, and
/// std::invalid_argument if two plots share an id.
std::string RenderMarkdown(const ReportDocument& doc, const std::filesystem::path& svg_dir,
                           const std::string& link_prefix);

/// RenderHtml written atomically to `path` (WriteFileAtomic, io/atomic_file.hpp; throws
/// std::runtime_error naming the path).
void WriteHtmlReport(const ReportDocument& doc, const std::filesystem::path& path);

/// RenderMarkdown written atomically to `md_path`, with the plots in the directory
/// `md_path.parent_path() / (md_path.stem() + "-plots")` linked as "STEM-plots/ID.svg".
/// Returns that directory. Throws as RenderMarkdown and WriteFileAtomic (io/atomic_file.hpp).
std::filesystem::path WriteMarkdownReport(const ReportDocument& doc,
                                          const std::filesystem::path& md_path);

}  // namespace acsroute
