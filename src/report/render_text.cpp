// Plain-text rendering of a ReportDocument (report.hpp): what `check`, `tune`, `run`,
// `simulate` and `reference` print on the terminal, from the same documents as the reports.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>
#include <vector>

#include "acsroute/report/report.hpp"

namespace acsroute {
namespace {

// Display width of UTF-8 text: code points (a continuation byte 10xxxxxx adds nothing).
std::size_t Width(std::string_view s) {
  std::size_t n = 0;
  for (const char c : s)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  return n;
}

std::string Pad(const std::string& s, std::size_t width, bool right) {
  const std::size_t w = Width(s);
  if (w >= width) return s;
  const std::string fill(width - w, ' ');
  return right ? fill + s : s + fill;
}

// A table cell that reads as a number: optional sign, digits, '.', exponent, '%', a factor
// ("181×"), or "-".
bool IsNumeric(std::string cell) {
  if (cell == "-" || cell == "n/a") return true;
  static const std::string kTimes = "×";
  if (cell.size() > kTimes.size() &&
      cell.compare(cell.size() - kTimes.size(), kTimes.size(), kTimes) == 0)
    cell.resize(cell.size() - kTimes.size());
  if (cell.empty()) return false;
  bool digit = false;
  for (std::size_t i = 0; i < cell.size(); ++i) {
    const char c = cell[i];
    if (std::isdigit(static_cast<unsigned char>(c)))
      digit = true;
    else if (c == '.' || c == '%' || ((c == '+' || c == '-') && (i == 0 || cell[i - 1] == 'e')))
      continue;
    else if (c == 'e' && digit && i + 1 < cell.size())
      continue;
    else
      return false;
  }
  return digit;
}

// `prefix` verbatim, then the words of `text` (split at blanks and line breaks) wrapped
// greedily at `width` columns; continuation lines are indented by `indent` spaces. A word longer
// than the line is kept whole (a path or a number must not be broken).
std::string Wrap(const std::string& prefix, std::string_view text, std::size_t width,
                 std::size_t indent) {
  std::string out, line = prefix;
  std::size_t line_width = Width(prefix);
  bool fresh = true;  // nothing of `text` on this line yet
  std::size_t i = 0;
  const auto blank = [](char c) { return c == ' ' || c == '\n' || c == '\t'; };
  while (true) {
    while (i < text.size() && blank(text[i])) ++i;
    if (i == text.size()) break;
    std::size_t j = i;
    while (j < text.size() && !blank(text[j])) ++j;
    const std::string_view word = text.substr(i, j - i);
    const std::size_t w = Width(word);
    if (!fresh && line_width + 1 + w > width) {
      out += line + "\n";
      line = std::string(indent, ' ');
      line_width = indent;
      fresh = true;
    }
    if (!fresh) {
      line += ' ';
      ++line_width;
    }
    line += word;
    line_width += w;
    fresh = false;
    i = j;
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return out + line + "\n";
}

const char* StatusPrefix(ReportStatus s) {
  switch (s) {
    case ReportStatus::kWarn:
      return "WARNING: ";
    case ReportStatus::kFail:
      return "FAIL: ";
    case ReportStatus::kOk:
    case ReportStatus::kNone:
      break;
  }
  return "";
}

void TextTable(const ReportTable& t, std::string* o) {
  if (!t.caption.empty()) *o += t.caption + ":\n";
  const std::size_t n = t.header.size();
  std::vector<std::size_t> width(n, 0);
  std::vector<bool> right(n, true);
  for (std::size_t c = 0; c < n; ++c) {
    width[c] = Width(t.header[c]);
    bool any_number = false;
    for (const auto& row : t.rows) {
      const std::string& cell = c < row.size() ? row[c] : std::string();
      width[c] = std::max(width[c], Width(cell));
      if (!IsNumeric(cell)) right[c] = false;
      if (cell != "-" && cell != "n/a") any_number = true;
    }
    if (!any_number) right[c] = false;  // a column of dashes only reads as text
  }
  const auto line = [&](const std::vector<std::string>& cells, const std::string& mark) {
    std::string s = "  ";
    for (std::size_t c = 0; c < n; ++c) {
      const std::string& cell = c < cells.size() ? cells[c] : std::string();
      // The last column is not padded on the left-aligned side: no trailing blanks.
      s += (c + 1 == n && !right[c]) ? cell : Pad(cell, width[c], right[c]);
      if (c + 1 < n) s += "  ";
    }
    s += mark;
    while (!s.empty() && s.back() == ' ') s.pop_back();
    *o += s + "\n";
  };
  line(t.header, "");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const ReportStatus st = r < t.row_status.size() ? t.row_status[r] : ReportStatus::kNone;
    line(t.rows[r], st == ReportStatus::kFail ? "  <-" : "");
  }
}

}  // namespace

std::string RenderText(const ReportDocument& doc, std::size_t width) {
  width = std::max<std::size_t>(width, 40);
  std::string o;
  if (!doc.title.empty()) o += doc.title + "\n";
  if (!doc.subtitle.empty()) o += Wrap("", doc.subtitle, width, 2);
  if (!doc.verdict.empty()) o += Wrap("verdict: ", doc.verdict, width, 2);
  for (const ReportSection& s : doc.sections) {
    if (!o.empty()) o += "\n";
    o += s.heading + "\n" + std::string(Width(s.heading), '-') + "\n";
    for (const ReportBlock& b : s.blocks) {
      if (const auto* p = std::get_if<ReportParagraph>(&b)) {
        o += Wrap(StatusPrefix(p->status), p->text, width, 2);
      } else if (const auto* l = std::get_if<ReportList>(&b)) {
        if (!l->lead.empty()) o += Wrap(StatusPrefix(l->status), l->lead, width, 2);
        for (const std::string& item : l->items) o += Wrap("  - ", item, width, 4);
      } else if (const auto* kv = std::get_if<ReportKeyValues>(&b)) {
        std::size_t key_width = 0;
        for (const auto& item : kv->items) key_width = std::max(key_width, Width(item.first));
        // A very long key would push every value off the line: cap the alignment column.
        key_width = std::min(key_width, width * 2 / 5);
        for (const auto& [k, v] : kv->items)
          o += Wrap("  " + Pad(k + ":", key_width + 1, false) + " ", v, width, key_width + 4);
      } else if (const auto* t = std::get_if<ReportTable>(&b)) {
        TextTable(*t, &o);
      } else if (const auto* plot = std::get_if<Plot>(&b)) {
        o += Wrap("", "(plot \"" + plot->title + "\": in the HTML or Markdown report)", width, 2);
      }
    }
  }
  return o;
}

}  // namespace acsroute
