#pragma once
/// @file report.hpp
/// Generic report document and its renderers (issue 6, "Reports"): a ReportDocument of ordered
/// sections made of paragraphs, key-value lists, tables and plots, rendered either as one
/// self-contained HTML5 page (inline CSS with print rules, inline SVG plots, no scripts, no
/// external URLs) or as Markdown with one SVG file per plot beside it. Both renderings come from
/// the same document, so they always show the same numbers. Plots: svg_plot.hpp; number and text
/// formatting: format.hpp. Nothing here knows about
/// satellites: feasibility_report.hpp assembles the acsroute report from a pipeline result.
/// Layer: io/report. docs/reports.md describes the report a reader gets.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "acsroute/report/format.hpp"
#include "acsroute/report/svg_plot.hpp"

namespace acsroute {

/// Status class of a verdict, paragraph or table row; rendered as the CSS class "ok", "warn",
/// "fail" (green, amber, red) and as a word in Markdown. kNone: not coloured.
enum class ReportStatus { kNone, kOk, kWarn, kFail };

/// "", "ok", "warn", "fail".
const char* StatusClass(ReportStatus status);

struct ReportParagraph {
  std::string text;
  ReportStatus status = ReportStatus::kNone;  ///< a coloured call-out when not kNone
};

/// A bulleted list (the reasons of an infeasible verdict), with an optional lead-in sentence.
struct ReportList {
  std::string lead;                           ///< shown before the items ("" for none)
  std::vector<std::string> items;             ///< one sentence or clause each
  ReportStatus status = ReportStatus::kNone;  ///< colours the whole list when not kNone
};

struct ReportKeyValues {
  std::vector<std::pair<std::string, std::string>> items;  ///< (key, formatted value)
};

struct ReportTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  ///< each as long as header
  std::vector<ReportStatus> row_status;        ///< empty, or one per row (pass/fail colouring)
  /// Empty, or one per row: a relative link the row's first cell points to ("" for none),
  /// without extension: the HTML rendering appends ".html" and the Markdown ".md", so that each
  /// format links its own sibling (the per-candidate report of a batch row).
  std::vector<std::string> row_links;
};

using ReportBlock = std::variant<ReportParagraph, ReportList, ReportKeyValues, ReportTable, Plot>;

struct ReportSection {
  std::string id;  ///< stable anchor, e.g. "summary"
  std::string heading;
  std::vector<ReportBlock> blocks;
};

struct ReportDocument {
  std::string title, subtitle;
  /// Where the document came from (io/provenance.hpp ProvenanceLine: tool version, date, input
  /// files and their SHA-256), shown small under the subtitle in HTML and Markdown; not in the
  /// terminal text (RenderText), whose outputs stay comparable run to run.
  std::string provenance;
  std::string verdict;  ///< one sentence shown under the title
  ReportStatus verdict_status = ReportStatus::kNone;
  std::vector<ReportSection> sections;
  std::string footer;  ///< e.g. "acsroute 0.1.0, scenario file ..."
  /// A page for wide tables: 1400 px instead of 1000 px in HTML (the batch report).
  bool wide = false;
};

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

/// The document as plain text for a terminal: the title, subtitle and "verdict: ..." line, then
/// each section under its underlined heading. Paragraphs are wrapped at `width` columns (a
/// coloured one is prefixed "WARNING: " or "FAIL: "), key-value lists are aligned on the keys,
/// tables are aligned in columns (a column whose every cell is a number, or "-", is aligned
/// right; a failed row is marked with "<-" after it, which is how a terminal without colour
/// shows the HTML's red row). Plots are not drawn: each is one line naming it, so that a reader
/// knows the HTML or Markdown report has it. Widths count UTF-8 code points, not bytes. The
/// footer is left out (it points to the report's documentation). Never throws.
std::string RenderText(const ReportDocument& doc, std::size_t width = 100);

/// RenderHtml written atomically to `path` (WriteFileAtomic, io/atomic_file.hpp; throws
/// std::runtime_error naming the path).
void WriteHtmlReport(const ReportDocument& doc, const std::filesystem::path& path);

/// RenderMarkdown written atomically to `md_path`, with the plots in the directory
/// `md_path.parent_path() / (md_path.stem() + "-plots")` linked as "STEM-plots/ID.svg".
/// Returns that directory. Throws as RenderMarkdown and WriteFileAtomic (io/atomic_file.hpp).
std::filesystem::path WriteMarkdownReport(const ReportDocument& doc,
                                          const std::filesystem::path& md_path);

}  // namespace acsroute
