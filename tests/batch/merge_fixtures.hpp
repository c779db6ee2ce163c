#pragma once
// What the merge tests (tests/batch/merge_test.cpp, tests/cli/merge_command_test.cpp) compare a
// merged output with: results.jsonl in index order, and a batch report without the lines that
// say how its rows came about.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace acsroute::test_util {

/// results.jsonl lines ordered by their "index".
inline std::vector<std::string> ByIndex(const std::string& text) {
  std::vector<std::string> lines = Lines(text);
  std::sort(lines.begin(), lines.end(), [](const std::string& a, const std::string& b) {
    return nlohmann::json::parse(a).at("index").get<std::size_t>() <
           nlohmann::json::parse(b).at("index").get<std::size_t>();
  });
  return lines;
}

/// A batch report without the lines that name how the rows came about (this run's counts, the
/// shard directories, the provenance line with the date): what else differs between a merge and
/// the unsharded run is a fault.
inline std::string WithoutRunLines(const std::string& report) {
  static const std::regex run_line(
      "(computed in this run|taken from results\\.jsonl|merged from|missing \\(in no shard|"
      "Made by acsroute)");
  std::string out;
  for (const std::string& l : Lines(report))
    if (!std::regex_search(l, run_line)) out += l + "\n";
  return out;
}

}  // namespace acsroute::test_util
