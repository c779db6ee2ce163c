#pragma once
// Test helpers shared by report_test.cpp and feasibility_report_test.cpp: a strict checker of the
// generated HTML, xmllint (libxml2-utils) as an independent XML parser when installed, and a
// headless-Chromium render to PNG.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"

// A test that needs an external tool (chromium, xmllint) skips without it on a developer's
// machine, but fails when ACSROUTE_REQUIRE_TOOLS is set (scripts/test.sh sets it): there the
// install script must have installed the tool, and a skip would hide a set-up bug (issue 10).
#define ACSROUTE_SKIP_OR_FAIL_WITHOUT_TOOL(message)            \
  do {                                                         \
    if (std::getenv("ACSROUTE_REQUIRE_TOOLS") != nullptr) {    \
      FAIL() << message << " (ACSROUTE_REQUIRE_TOOLS is set)"; \
    }                                                          \
    GTEST_SKIP() << message;                                   \
  } while (false)

namespace acsroute::test_util {

// Result of the strict parse: the first error ("" when well-formed) and every id attribute.
struct HtmlCheck {
  std::string error;
  std::set<std::string> ids;
  std::size_t elements = 0;
};

// A strict parser for the polyglot HTML the renderer writes, stricter than HTML5 itself:
// every element closed in order (void elements must be written "<meta .../>"), every attribute
// double-quoted, no '<' or '>' in text or attribute values (they must be escaped), every '&'
// an entity reference, the raw text of <style> free of "</". Anything else is an error.
inline HtmlCheck CheckHtml(const std::string& html) {
  HtmlCheck r;
  std::vector<std::string> stack;
  std::size_t i = 0;
  auto fail = [&](const std::string& what) {
    if (r.error.empty()) {
      const std::size_t line = 1 + std::count(html.begin(), html.begin() + i, '\n');
      r.error = "line " + std::to_string(line) + ": " + what;
    }
  };
  auto check_text = [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      if (html[k] == '>') return fail("unescaped '>' in text");
      if (html[k] == '&') {
        std::size_t semi = html.find(';', k);
        if (semi == std::string::npos || semi - k > 10) return fail("bare '&' in text");
        for (std::size_t m = k + 1; m < semi; ++m)
          if (!std::isalnum(static_cast<unsigned char>(html[m])) && html[m] != '#')
            return fail("bad entity reference");
      }
    }
  };
  while (i < html.size() && r.error.empty()) {
    const std::size_t lt = html.find('<', i);
    check_text(i, lt == std::string::npos ? html.size() : lt);
    if (lt == std::string::npos) break;
    i = lt;
    if (html.compare(i, 4, "<!--") == 0) {
      const std::size_t e = html.find("-->", i);
      if (e == std::string::npos) return fail("unterminated comment"), r;
      i = e + 3;
      continue;
    }
    if (html.compare(i, 9, "<!DOCTYPE") == 0) {
      i = html.find('>', i) + 1;
      continue;
    }
    const bool closing = html[i + 1] == '/';
    std::size_t k = i + (closing ? 2 : 1);
    std::string name;
    while (k < html.size() && (std::isalnum(static_cast<unsigned char>(html[k])) || html[k] == '-'))
      name += html[k++];
    if (name.empty()) return fail("'<' not starting a tag"), r;
    if (closing) {
      if (html[k] != '>') return fail("junk in closing tag </" + name + ">"), r;
      if (stack.empty() || stack.back() != name)
        return fail("</" + name + "> closes " +
                    (stack.empty() ? "nothing" : "<" + stack.back() + ">")),
               r;
      stack.pop_back();
      i = k + 1;
      continue;
    }
    // Attributes: name="value" separated by whitespace.
    bool self_closing = false;
    for (;;) {
      while (k < html.size() && std::isspace(static_cast<unsigned char>(html[k]))) ++k;
      if (k >= html.size()) return fail("unterminated tag <" + name), r;
      if (html[k] == '>') {
        ++k;
        break;
      }
      if (html.compare(k, 2, "/>") == 0) {
        self_closing = true;
        k += 2;
        break;
      }
      std::string attr;
      while (k < html.size() && (std::isalnum(static_cast<unsigned char>(html[k])) ||
                                 html[k] == '-' || html[k] == ':'))
        attr += html[k++];
      if (attr.empty() || html[k] != '=' || html[k + 1] != '"')
        return fail("attribute of <" + name + "> not written name=\"value\""), r;
      const std::size_t vb = k + 2, ve = html.find('"', vb);
      if (ve == std::string::npos) return fail("unterminated attribute value"), r;
      const std::string value = html.substr(vb, ve - vb);
      if (value.find_first_of("<>") != std::string::npos)
        return fail("'<' or '>' in an attribute value"), r;
      if (attr == "id") {
        if (!r.ids.insert(value).second) return fail("duplicate id '" + value + "'"), r;
      }
      k = ve + 1;
    }
    ++r.elements;
    i = k;
    if (self_closing) continue;
    static const std::set<std::string> kVoid{"meta", "link", "br", "hr", "img", "input"};
    if (kVoid.count(name))
      return fail("void element <" + name + "> not written <" + name + "/>"), r;
    if (name == "style" || name == "script") {
      const std::size_t e = html.find("</", i);
      if (e == std::string::npos || html.compare(e, name.size() + 3, "</" + name + ">") != 0)
        return fail("raw text of <" + name + "> contains '</'"), r;
      i = e + name.size() + 3;
      continue;
    }
    stack.push_back(name);
  }
  if (r.error.empty() && !stack.empty()) r.error = "unclosed <" + stack.back() + ">";
  return r;
}

// The visible text of the page (tags and <style> removed), lower-cased, for token searches.
inline std::string VisibleTextLower(const std::string& html) {
  std::string out;
  bool in_tag = false;
  for (std::size_t i = 0; i < html.size(); ++i) {
    if (!in_tag && html.compare(i, 6, "<style") == 0) {
      i = html.find("</style>", i) + 7;
      continue;
    }
    if (html[i] == '<') {
      in_tag = true;
      out += ' ';
    } else if (html[i] == '>') {
      in_tag = false;
    } else if (!in_tag) {
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(html[i])));
    }
  }
  return out;
}

// Does `text` contain `word` as a whole token (not inside a longer word such as "infeasible")?
inline bool HasToken(const std::string& text, const std::string& word) {
  for (std::size_t p = text.find(word); p != std::string::npos; p = text.find(word, p + 1)) {
    const bool left = p == 0 || !std::isalnum(static_cast<unsigned char>(text[p - 1]));
    const std::size_t e = p + word.size();
    const bool right = e >= text.size() || !std::isalnum(static_cast<unsigned char>(text[e]));
    if (left && right) return true;
  }
  return false;
}

// Small parsers for the tests (no std::regex: GCC 12 at -O1 with the sanitizers reports
// false "maybe-uninitialized" warnings inside libstdc++'s <regex>, and the suite builds with
// -Werror).

// Every tag `<name ...>` or `<name .../>` of `markup` that contains `must_contain`.
inline std::vector<std::string> Tags(const std::string& markup, const std::string& name,
                                     const std::string& must_contain = "") {
  std::vector<std::string> out;
  const std::string open = "<" + name + " ";
  for (std::size_t p = markup.find(open); p != std::string::npos; p = markup.find(open, p + 1)) {
    const std::size_t e = markup.find('>', p);
    if (e == std::string::npos) break;
    const std::string tag = markup.substr(p, e - p + 1);
    if (tag.find(must_contain) != std::string::npos) out.push_back(tag);
  }
  return out;
}

// The value of attribute `attr` in a tag ("" when absent).
inline std::string Attr(const std::string& tag, const std::string& attr) {
  const std::string key = " " + attr + "=\"";
  const std::size_t p = tag.find(key);
  if (p == std::string::npos) return "";
  const std::size_t b = p + key.size();
  return tag.substr(b, tag.find('"', b) - b);
}

inline double AttrNumber(const std::string& tag, const std::string& attr) {
  const std::string v = Attr(tag, attr);
  return v.empty() ? NAN : std::stod(v);
}

// Targets of the Markdown links "[text](target)" and "![alt](target)", in order.
inline std::vector<std::string> MarkdownLinkTargets(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t p = text.find("]("); p != std::string::npos; p = text.find("](", p + 2)) {
    const std::size_t e = text.find(')', p + 2);
    if (e == std::string::npos) break;
    out.push_back(text.substr(p + 2, e - p - 2));
  }
  return out;
}

// The longest run of consecutive digits in `text`.
inline std::string LongestDigitRun(const std::string& text) {
  std::string best, cur;
  for (char c : text) {
    if (std::isdigit(static_cast<unsigned char>(c))) {
      cur += c;
      if (cur.size() > best.size()) best = cur;
    } else {
      cur.clear();
    }
  }
  return best;
}

// Runs a shell command, capturing stdout and stderr together.
inline CommandResult RunCommand(const std::string& cmd) { return RunShell(cmd + " 2>&1"); }

inline bool HaveCommand(const std::string& name) {
  return RunCommand("command -v " + name + " >/dev/null").code == 0;
}

// "chromium" (Debian) or "chromium-browser" (Ubuntu), or "" when neither is on PATH.
inline std::string FindChromium() {
  for (const char* name : {"chromium", "chromium-browser"})
    if (HaveCommand(name)) return name;
  return "";
}

struct ChromiumRender {
  int code = -1;
  std::string log;                  // chromium's whole stderr/stdout
  std::vector<std::string> errors;  // the lines that report a problem of the page itself
};

// Page problems in Chromium's log (--enable-logging=stderr --v=0). The page has no scripts, so
// any message the page's console receives ("...:CONSOLE(...)] ...", which is also where
// "Uncaught ..." script errors appear) is a problem, as is a failed load ("net::ERR_"). The rest
// of the log is the browser's own start-up noise in a container without a desktop session -
// "Failed to connect to the bus" (no D-Bus), vaapi/drm "no devices" (no GPU), the sandbox
// warning of --no-sandbox, and the Debian wrapper script's "unexpected operator" - which says
// nothing about the page and is ignored.
inline std::vector<std::string> PageErrors(const std::string& log) {
  std::vector<std::string> errors;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find(":CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos ||
        line.find("net::ERR_") != std::string::npos)
      errors.push_back(line);
  return errors;
}

// Renders file `html` to `png` with headless Chromium at 1200 x `height` px (60 s timeout, a
// private profile directory under `work_dir` so parallel tests do not share one).
inline ChromiumRender RenderWithChromium(const std::string& chromium,
                                         const std::filesystem::path& html,
                                         const std::filesystem::path& png,
                                         const std::filesystem::path& work_dir, int height = 3000) {
  const std::string cmd = "timeout 60 " + chromium +
                          " --headless=new --no-sandbox --disable-gpu --enable-logging=stderr "
                          "--v=0 --no-first-run --user-data-dir=" +
                          (work_dir / "chromium-profile").string() +
                          " --screenshot=" + png.string() + " --window-size=1200," +
                          std::to_string(height) + " file://" +
                          std::filesystem::absolute(html).string();
  const CommandResult c = RunCommand(cmd);
  ChromiumRender r;
  r.code = c.code;
  r.log = c.out;
  r.errors = PageErrors(c.out);
  return r;
}

// PNG signature and the IHDR size; width/height 0 when the file is not a PNG.
struct PngInfo {
  bool signature_ok = false;
  unsigned width = 0, height = 0;
  std::size_t bytes = 0;
};
inline PngInfo ReadPngInfo(const std::filesystem::path& png) {
  PngInfo info;
  const std::string data = ReadText(png);
  info.bytes = data.size();
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (data.size() < 24) return info;
  info.signature_ok = std::equal(kSig, kSig + 8, data.begin(), [](unsigned char a, char b) {
    return a == static_cast<unsigned char>(b);
  });
  if (!info.signature_ok || data.compare(12, 4, "IHDR") != 0) return info;
  auto be32 = [&](std::size_t o) {
    unsigned v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(data[o + k]);
    return v;
  };
  info.width = be32(16);
  info.height = be32(20);
  return info;
}

}  // namespace acsroute::test_util
