// The malformed-input corpus (tests/data/malformed/, described in its README.md): one test per
// case of cases.json. Each case builds its input (a merge patch over a valid scenario, a JSON
// value, raw text, a committed file, a generated huge text, or a FIFO / directory / missing /
// oversized file), runs the acsroute executable on it and checks the exact exit code and the
// message fragments a user needs: the file, the JSON path or line:column, what was expected and
// what was found. Every case also checks what holds for any bad input: the process exits (no
// signal), nlohmann's internal messages do not leak, and the message stays short.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace {

using acsroute::testing::RunCli;
using acsroute::testing::RunResult;
using nlohmann::json;
namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(ACSROUTE_SOURCE_DIR) / "tests/data/malformed";

struct Case {
  std::string name;
  json spec;
};

// gtest prints a parameter in failure messages and in --gtest_list_tests.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> LoadCases() {
  std::ifstream in(kCorpus / "cases.json");
  const json doc = json::parse(in);
  std::vector<Case> cases;
  for (const json& c : doc.at("cases")) cases.push_back({c.at("name").get<std::string>(), c});
  return cases;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (auto p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

struct Vars {
  std::string in, dir, valid, corpus;
  std::string operator()(std::string s) const {
    s = Replace(s, "{in}", in);
    s = Replace(s, "{dir}", dir);
    s = Replace(s, "{valid}", valid);
    return Replace(s, "{corpus}", corpus);
  }
};

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

// Writes the case's input into `dir` and returns its path (or the committed file's).
fs::path MakeInput(const json& c, const fs::path& dir) {
  const fs::path in = dir / (c.at("name").get<std::string>() + c.value("ext", ".json"));
  if (c.contains("patch")) {
    json doc = ReadJson(kCorpus / c.value("patch_base", "valid/scenario.json"));
    doc.merge_patch(c.at("patch"));
    WriteText(in, doc.dump(2));
  } else if (c.contains("json")) {
    WriteText(in, c.at("json").dump(2));
  } else if (c.contains("text")) {
    WriteText(in, c.at("text").get<std::string>());
  } else if (c.contains("lines")) {  // JSON Lines: one compact entry per line
    std::string text;
    for (const json& line : c.at("lines"))
      text += (line.is_string() ? line.get<std::string>() : line.dump()) + "\n";
    WriteText(in, text);
  } else if (c.contains("generate")) {  // [[TEXT, COUNT], ...]: each TEXT repeated COUNT times
    std::string text;
    for (const json& seg : c.at("generate")) {
      const std::string unit = seg.at(0).get<std::string>();
      const auto count = seg.at(1).get<std::size_t>();
      if (unit.size() == 1) {
        text.append(count, unit[0]);  // 16 MB keys: one allocation, not 16 million appends
      } else {
        for (std::size_t i = 0; i < count; ++i) text += unit;
      }
    }
    WriteText(in, text);
  } else if (c.contains("file")) {
    return kCorpus / "files" / c.at("file").get<std::string>();
  } else if (c.contains("special")) {
    const std::string kind = c.at("special").get<std::string>();
    if (kind == "fifo") {
      EXPECT_EQ(::mkfifo(in.c_str(), 0600), 0);
    } else if (kind == "directory") {
      fs::create_directories(in);
    } else if (kind == "sparse") {  // a sparse file of `size_mib`: no disk, no time
      { std::ofstream create(in); }
      fs::resize_file(in, c.at("size_mib").get<std::uintmax_t>() << 20);
    } else if (kind == "dev_zero") {
      return "/dev/zero";
    }  // "missing": nothing is written
  }
  return in;
}

class MalformedInput : public ::testing::TestWithParam<Case> {};

TEST_P(MalformedInput, ExitCodeAndMessage) {
  const json& c = GetParam().spec;
  acsroute::test_util::TempDir dir("malformed_" + GetParam().name);
  Vars vars;
  vars.dir = dir.path.string();
  vars.valid = (kCorpus / "valid/scenario.json").string();
  vars.corpus = kCorpus.string();
  // Extra files beside the input (a route file a scenario names, a sweep's base).
  if (c.contains("extra_files"))
    for (const auto& [name, content] : c.at("extra_files").items())
      WriteText(dir.path / name, content == "@valid"   ? acsroute::test_util::ReadText(vars.valid)
                                 : content.is_string() ? vars(content.get<std::string>())
                                                       : content.dump(2));
  vars.in = MakeInput(c, dir.path).string();

  const RunResult r = RunCli(vars(c.value("args", "check {in}")) + " </dev/null");
  ASSERT_GE(r.code, 0) << "the process did not exit normally (a signal)\n" << r.err;
  EXPECT_EQ(r.code, c.at("code").get<int>()) << "stderr:\n" << r.err << "stdout:\n" << r.out;
  for (const json& f : c.value("stderr", json::array()))
    EXPECT_NE(r.err.find(vars(f.get<std::string>())), std::string::npos)
        << "missing in stderr: " << vars(f.get<std::string>()) << "\nstderr:\n"
        << r.err;
  for (const json& f : c.value("stdout", json::array()))
    EXPECT_NE(r.out.find(vars(f.get<std::string>())), std::string::npos)
        << "missing in stdout: " << vars(f.get<std::string>()) << "\nstdout:\n"
        << r.out;
  if (c.contains("results")) {
    const std::string results = acsroute::test_util::ReadText(dir.path / "out/results.jsonl");
    for (const json& f : c.at("results"))
      EXPECT_NE(results.find(vars(f.get<std::string>())), std::string::npos)
          << "missing in results.jsonl: " << vars(f.get<std::string>()) << "\nresults:\n"
          << results.substr(0, 4000);
  }
  // Every message about a file names it (the input, unless the case says which).
  if (c.value("names_input", c.at("code") == 2 && !c.contains("results"))) {
    EXPECT_NE(r.err.find(vars.in), std::string::npos) << "the input is not named:\n" << r.err;
  }
  EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
  // Short: no echo of a huge key or number, no 309-digit bound. The longest legitimate message
  // lists a section's valid keys (about 400 characters) after a temporary path.
  EXPECT_LT(r.err.size(), c.value("max_stderr", 1000u)) << r.err.substr(0, 2000);
}

INSTANTIATE_TEST_SUITE_P(Corpus, MalformedInput, ::testing::ValuesIn(LoadCases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.name;
                         });

}  // namespace
