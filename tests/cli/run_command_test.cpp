// End-to-end tests of `acsroute run`: the whole pipeline with HTML and Markdown reports.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "cli_runner.hpp"

namespace {

using acsroute::testing::RunCli;
using acsroute::testing::RunResult;

std::string Read(const std::filesystem::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), {}};
}

const std::string kSrc = ACSROUTE_SOURCE_DIR;

TEST(RunCommand, WritesBothReportsWithRetunedGains) {
  // --retune designs gains even though waypoints-example gives some (its own give 28.5 m,
  // beyond the 15 m target; the tuned ones meet it).
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("acsroute_run_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const RunResult r =
      RunCli("run " + kSrc + "/scenarios/waypoints-example.json --retune --json --report " +
             (dir / "w.html").string() + " --report " + (dir / "w.md").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["gains_source"], "tuned");
  EXPECT_TRUE(j["simulated"].is_object());
  const std::string html = Read(dir / "w.html");
  for (const char* id : {"summary", "inputs", "checks", "gains", "confirmation", "plots"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_EQ(html.find("http://"), std::string::npos);
  // Every Markdown link points to a file that exists.
  const std::string md = Read(dir / "w.md");
  const std::regex link(R"(\]\(([^)]+)\))");
  int links = 0;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), link); it != std::sregex_iterator();
       ++it) {
    const std::string target = (*it)[1];
    if (target.rfind("#", 0) == 0) continue;  // in-page anchor
    EXPECT_TRUE(std::filesystem::exists(dir / target)) << target;
    ++links;
  }
  EXPECT_GE(links, 7);  // the seven plots
  std::filesystem::remove_all(dir);
}

TEST(RunCommand, BadReportExtensionIsRejectedBeforeTheAnalysis) {
  const RunResult r = RunCli("run " + kSrc + "/scenarios/paper-l1000.json --report out.pdf");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("out.pdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(".html or .md"), std::string::npos) << r.err;
}

TEST(RunCommand, InfeasibleRouteExitsOne) {
  const RunResult r = RunCli("run " + kSrc + "/scenarios/paper-l3000.json");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.out.find("infeasible"), std::string::npos);
}

}  // namespace
