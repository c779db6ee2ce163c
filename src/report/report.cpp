#include "acsroute/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <stdexcept>
#include <system_error>

#include "acsroute/io/atomic_file.hpp"

namespace acsroute {
namespace {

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

}  // namespace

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

namespace {

constexpr const char* kCss = R"css(
:root { --ok: #1a7f37; --warn: #9a6700; --fail: #cf222e; --muted: #57606a; --line: #d0d7de; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", system-ui, -apple-system, "Segoe UI", Arial, sans-serif;
       color: #1f2328; background: #ffffff; max-width: 1000px; margin: 0 auto;
       padding: 16px 24px 40px; line-height: 1.45; font-size: 15px; }
body.wide { max-width: 1400px; }
body.wide table { width: 100%; }
body.wide td.num { white-space: normal; }
h1 { font-size: 1.6em; margin: 0.3em 0 0.1em; }
h2 { font-size: 1.25em; border-bottom: 1px solid var(--line); padding-bottom: 0.2em;
     margin-top: 1.8em; }
.subtitle { color: var(--muted); margin-top: 0; }
.provenance { color: var(--muted); font-size: 0.8em; margin-top: -0.5em; overflow-wrap: anywhere; }
.verdict, .callout { padding: 0.6em 0.9em; border-radius: 6px; border-left: 6px solid #8c959f;
                     background: #f6f8fa; }
.verdict { font-weight: bold; font-size: 1.05em; }
.ok.verdict, .ok.callout { border-left-color: var(--ok); background: #dafbe1; }
.warn.verdict, .warn.callout { border-left-color: var(--warn); background: #fff8c5; }
.fail.verdict, .fail.callout { border-left-color: var(--fail); background: #ffebe9; }
nav.toc ol { columns: 2; margin: 0.4em 0; }
table { border-collapse: collapse; margin: 0.6em 0 1em; font-size: 0.9em; }
caption { caption-side: top; text-align: left; color: var(--muted); padding-bottom: 0.3em; }
th, td { border: 1px solid var(--line); padding: 3px 8px; text-align: left; vertical-align: top;
         overflow-wrap: break-word; }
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
  body, body.wide { max-width: none; padding: 0; font-size: 10pt; }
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
  } else if (const auto* l = std::get_if<ReportList>(&block)) {
    const std::string cls = l->status == ReportStatus::kNone
                                ? ""
                                : fmt::format(" class=\"callout {}\"", StatusClass(l->status));
    *o += fmt::format("<div{}>\n", cls);
    if (!l->lead.empty()) *o += fmt::format("<p>{}</p>\n", EscapeHtml(l->lead));
    *o += "<ul>\n";
    for (const std::string& item : l->items) *o += fmt::format("<li>{}</li>\n", EscapeHtml(item));
    *o += "</ul>\n</div>\n";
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
      const std::string link = r < t->row_links.size() ? t->row_links[r] : std::string();
      for (std::size_t c = 0; c < t->rows[r].size(); ++c) {
        std::string cell = EscapeHtml(t->rows[r][c]);
        if (c == 0 && !link.empty())
          cell = fmt::format("<a href=\"{}.html\">{}</a>", EscapeHtml(link), cell);
        *o += c < numeric.size() && numeric[c] ? fmt::format("<td class=\"num\">{}</td>", cell)
                                               : fmt::format("<td>{}</td>", cell);
      }
      *o += "</tr>\n";
    }
    *o += "</tbody>\n</table>\n";
  } else if (const auto* plot = std::get_if<Plot>(&block)) {
    *o += fmt::format("<figure id=\"fig-{}\">\n", plot_id);
    *o += RenderSvgElement(*plot);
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

std::string RenderHtml(const ReportDocument& doc) {
  const std::vector<std::string> ids = PlotIds(doc);
  std::string o;
  o.reserve(1 << 16);
  o += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n";
  o += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n";
  o += fmt::format("<title>{}</title>\n<style>{}</style>\n</head>\n<body{}>\n",
                   EscapeHtml(doc.title), kCss, doc.wide ? " class=\"wide\"" : "");
  o += fmt::format("<header>\n<h1>{}</h1>\n", EscapeHtml(doc.title));
  if (!doc.subtitle.empty())
    o += fmt::format("<p class=\"subtitle\">{}</p>\n", EscapeHtml(doc.subtitle));
  if (!doc.provenance.empty())
    o += fmt::format("<p class=\"provenance\">{}</p>\n", EscapeHtml(doc.provenance));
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
  if (!doc.provenance.empty())
    o += fmt::format("<sub>{}</sub>\n\n", EscapeMarkdown(doc.provenance));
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
      } else if (const auto* l = std::get_if<ReportList>(&b)) {
        const std::string word = MarkdownStatusWord(l->status);
        if (!l->lead.empty() || !word.empty())
          o += fmt::format("{}{}\n\n", word.empty() ? "" : "**" + word + ":** ",
                           EscapeMarkdown(l->lead));
        for (const std::string& item : l->items) o += fmt::format("- {}\n", EscapeMarkdown(item));
        o += "\n";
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
        for (std::size_t r = 0; r < t->rows.size(); ++r) {
          const auto& row = t->rows[r];
          const std::string link = r < t->row_links.size() ? t->row_links[r] : std::string();
          o += "|";
          for (std::size_t c = 0; c < t->header.size(); ++c) {
            std::string cell = c < row.size() ? EscapeMarkdown(row[c]) : std::string();
            if (c == 0 && !link.empty()) cell = fmt::format("[{}]({}.md)", cell, link);
            o += fmt::format(" {} |", cell);
          }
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