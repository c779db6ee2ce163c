#include "acsroute/io/json_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include "acsroute/math/angles.hpp"

namespace acsroute {

using nlohmann::json;

namespace {

// ---------------------------------------------------------------------------------------------
// JSON text: syntax errors with line/column, duplicate keys.

// Line and column (1-based) of the byte at index `pos` of `text`. The column counts UTF-8 code
// points, as editors do, not bytes.
std::pair<std::size_t, std::size_t> LineColumn(const std::string& text, std::size_t pos) {
  pos = std::min(pos, text.size());
  std::size_t line = 1, column = 1;
  // A UTF-8 byte-order mark (which the parser skips) is not a column.
  const std::size_t first = text.rfind("\xEF\xBB\xBF", 0) == 0 ? std::min<std::size_t>(3, pos) : 0;
  for (std::size_t i = first; i < pos; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xC0) != 0x80) {  // not a UTF-8 continuation byte
      ++column;
    }
  }
  return {line, column};
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at line L,
// column C: " prefix (we print our own position).
std::string ParseErrorDetail(const std::string& what) {
  std::string s = what;
  if (const auto bracket = s.find("] "); s.rfind("[json.exception.", 0) == 0 && bracket != s.npos)
    s = s.substr(bracket + 2);
  if (s.rfind("parse error", 0) == 0) {
    if (const auto colon = s.find(": "); colon != s.npos) s = s.substr(colon + 2);
  }
  return s;
}

// Tracks where the parser is (for the path in a duplicate-key message) and the keys seen in
// every open object.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& file) : file_(file) {}

  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        stack_.emplace_back().is_array = false;
        break;
      case json::parse_event_t::array_start:
        stack_.emplace_back().is_array = true;
        break;
      case json::parse_event_t::key: {
        Frame& top = stack_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second)
          throw InputError::Detail(file_, PathOfTop(), fmt::format("duplicate key '{}'", top.key));
        break;
      }
      case json::parse_event_t::value:
        ChildDone();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack_.pop_back();
        ChildDone();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool is_array = false;
    std::size_t index = 0;  // arrays: index of the element being read
    std::string key;        // objects: key of the member being read
    std::set<std::string> keys;
  };

  void ChildDone() {
    if (!stack_.empty() && stack_.back().is_array) ++stack_.back().index;
  }
  // JSON path of the innermost open container.
  std::string PathOfTop() const {
    std::string path;
    for (std::size_t i = 0; i + 1 < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      if (f.is_array)
        path += fmt::format("[{}]", f.index);
      else
        path += (path.empty() ? "" : ".") + f.key;
    }
    return path;
  }

  const std::string& file_;
  std::vector<Frame> stack_;
};

// ---------------------------------------------------------------------------------------------
// Helpers of the typed access.

std::string Num(double v) { return fmt::format("{}", v); }

// Optimal string alignment distance (Levenshtein plus adjacent transpositions), case-folded.
std::size_t EditDistance(std::string_view a, std::string_view b) {
  auto lower = [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  };
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1]))
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

// The candidate closest to `word`, if it is close enough to be a plausible typo.
std::optional<std::string> ClosestMatch(std::string_view word,
                                        const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = EditDistance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  if (best && best_d <= std::max<std::size_t>(2, word.size() / 3)) return best;
  return std::nullopt;
}

std::string JoinQuoted(const std::vector<std::string>& items, std::string_view quote) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += ", ";
    s += fmt::format("{}{}{}", quote, items[i], quote);
  }
  return s;
}

}  // namespace

std::string JsonPathJoin(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}
std::string JsonPathIndex(const std::string& path, std::size_t i) {
  return fmt::format("{}[{}]", path, i);
}

// Reads one JSON number at `path`: type, finiteness, range.
double ReadNumber(const json& v, const std::string& file, const std::string& path,
                  const Range& range) {
  if (!v.is_number()) throw InputError(file, path, "a number", DescribeJsonValue(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw InputError(file, path, "a finite number", Num(x));
  if (!range.Contains(x)) throw InputError(file, path, range.Describe(), Num(x));
  return x;
}

// Reads an array of exactly n finite numbers.
std::vector<double> ReadNumbers(const json& v, const std::string& file, const std::string& path,
                                std::size_t n, std::string_view what) {
  const std::string expected = fmt::format("{} (an array of {} numbers)", what, n);
  if (!v.is_array()) throw InputError(file, path, expected, DescribeJsonValue(v));
  if (v.size() != n)
    throw InputError(file, path, expected, fmt::format("an array of {} elements", v.size()));
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(ReadNumber(v[i], file, JsonPathIndex(path, i), Range::Any()));
  return out;
}

// A 3x3 matrix written as three rows of three numbers.
Eigen::Matrix3d ReadMatrix3(const json& v, const std::string& file, const std::string& path) {
  const std::string expected = "a 3x3 matrix (an array of 3 rows of 3 numbers)";
  if (!v.is_array()) throw InputError(file, path, expected, DescribeJsonValue(v));
  if (v.size() != 3)
    throw InputError(file, path, expected, fmt::format("an array of {} elements", v.size()));
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    const auto row = ReadNumbers(v[i], file, JsonPathIndex(path, i), 3, "a matrix row");
    for (int j = 0; j < 3; ++j) m(i, j) = row[j];
  }
  return m;
}

// ---------------------------------------------------------------------------------------------
// Section.

Section::Section(const json& j, std::string path, const std::string& file)
    : j_(j), path_(std::move(path)), file_(file) {
  if (!j_.is_object()) throw InputError(file_, path_, "an object", DescribeJsonValue(j_));
}

void Section::AllowOnly(const std::vector<std::string>& allowed) const {
  for (const auto& [key, value] : j_.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    if (const auto guess = ClosestMatch(key, allowed))
      throw InputError::Detail(file_, path_,
                               fmt::format("unknown key '{}' (did you mean '{}'?)", key, *guess));
    throw InputError::Detail(
        file_, path_,
        fmt::format("unknown key '{}' (valid keys: {})", key, JoinQuoted(allowed, "'")));
  }
}

void Section::AllowOnlyFor(const std::vector<std::string>& allowed,
                           std::string_view context) const {
  for (const auto& [key, value] : j_.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    throw InputError::Detail(file_, path_,
                             fmt::format("key '{}' does not apply to {} (valid keys: {})", key,
                                         context, JoinQuoted(allowed, "'")));
  }
}

const json& Section::Get(std::string_view key) const {
  if (!Has(key)) throw InputError(file_, path_, fmt::format("key '{}' (required)", key), "nothing");
  return j_.at(key);
}

double Section::Number(std::string_view key, const Range& range) const {
  return ReadNumber(Get(key), file_, PathOf(key), range);
}
double Section::Number(std::string_view key, const Range& range, double fallback) const {
  return Has(key) ? Number(key, range) : fallback;
}
std::optional<double> Section::OptionalNumber(std::string_view key, const Range& range) const {
  if (!Has(key)) return std::nullopt;
  return Number(key, range);
}
double Section::Degrees(std::string_view key, const Range& range_deg) const {
  return Number(key, range_deg) * kRadPerDeg;
}
double Section::Degrees(std::string_view key, const Range& range_deg, double fallback_deg) const {
  return Number(key, range_deg, fallback_deg) * kRadPerDeg;
}

bool Section::Bool(std::string_view key, bool fallback) const {
  if (!Has(key)) return fallback;
  const json& v = Get(key);
  if (!v.is_boolean()) throw InputError(file_, PathOf(key), "true or false", DescribeJsonValue(v));
  return v.get<bool>();
}

std::string Section::String(std::string_view key) const {
  const json& v = Get(key);
  if (!v.is_string()) throw InputError(file_, PathOf(key), "a string", DescribeJsonValue(v));
  return v.get<std::string>();
}
std::string Section::String(std::string_view key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

std::string Section::Choice(std::string_view key, const std::vector<std::string>& choices,
                            const std::optional<std::string>& fallback) const {
  if (!Has(key) && fallback) return *fallback;
  const std::string s = String(key);
  if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  std::string found = fmt::format("\"{}\"", s);
  if (const auto guess = ClosestMatch(s, choices))
    found += fmt::format(" (did you mean \"{}\"?)", *guess);
  throw InputError(file_, PathOf(key), fmt::format("one of {}", JoinQuoted(choices, "\"")), found);
}

Section Section::Child(std::string_view key) const { return Section(Get(key), PathOf(key), file_); }
std::optional<Section> Section::OptionalChild(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return Child(key);
}

std::string Section::ExactlyOne(const std::string& a, const std::string& b) const {
  const bool ha = Has(a), hb = Has(b);
  if (ha != hb) return ha ? a : b;
  throw InputError(file_, path_, fmt::format("exactly one of '{}' and '{}'", a, b),
                   ha ? "both" : "neither");
}
void Section::AtMostOne(const std::string& a, const std::string& b) const {
  if (Has(a) && Has(b))
    throw InputError(file_, path_, fmt::format("at most one of '{}' and '{}'", a, b), "both");
}

InputError Section::Error(std::string_view key, const std::string& expected,
                          const std::string& found) const {
  return InputError(file_, PathOf(key), expected, found);
}
InputError Section::Detail(std::string_view key, const std::string& detail) const {
  return InputError::Detail(file_, key.empty() ? path_ : PathOf(key), detail);
}

std::string DescribeJsonValue(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return fmt::format("a boolean {}", v.get<bool>() ? "true" : "false");
    case json::value_t::string: {
      // Long strings are cut so that the message stays one line.
      const std::string d = v.dump();
      if (d.size() <= 42) return fmt::format("a string {}", d);
      return fmt::format("a string {}...\"", d.substr(0, 38));
    }
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      return fmt::format("a number {}", v.dump());
    case json::value_t::number_float:
      return fmt::format("a number {}", Num(v.get<double>()));
    case json::value_t::array: {
      if (v.empty()) return "an empty array";
      const std::string d = v.dump();
      if (d.size() <= 40) return fmt::format("an array {}", d);
      return fmt::format("an array of {} elements", v.size());
    }
    case json::value_t::object:
      return v.empty() ? "an empty object" : "an object";
    case json::value_t::binary:
    case json::value_t::discarded:
      break;
  }
  return "an unsupported value";
}

json ParseJsonText(const std::string& text, const std::string& file) {
  DuplicateKeyCheck check(file);
  try {
    return json::parse(text, std::ref(check));
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based position of the last character read, the one that broke the syntax.
    const std::size_t pos = e.byte == 0 ? 0 : e.byte - 1;
    const auto [line, column] = LineColumn(text, pos);
    throw InputError::Detail(file, "",
                             fmt::format("invalid JSON at line {}, column {}: {}", line, column,
                                         ParseErrorDetail(e.what())));
  }
}

std::string ReadTextFile(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError::Detail(file, "", "cannot open file (it is a directory)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::Detail(file, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError::Detail(file, "", "cannot read file");
  return text.str();
}

json ReadJsonFile(const std::filesystem::path& path) {
  return ParseJsonText(ReadTextFile(path), path.string());
}

}  // namespace acsroute
