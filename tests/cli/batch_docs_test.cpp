// docs/batch.md's example table is what the shipped example produces (issue 16): the test runs
// `acsroute batch` on scenarios/batch-example.jsonl over paper-l1000 and compares the first six
// columns of the report's candidate table with the block between the markers in the doc.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "test_util.hpp"

namespace acsroute {
namespace {

using acsroute::test_util::ReadText;
using acsroute::test_util::TempDir;
using acsroute::testing::RunCli;
using acsroute::testing::RunResult;

const std::string kSrc = ACSROUTE_SOURCE_DIR;

// The table rows of a Markdown text from the line starting "| id |" to the first non-table line,
// each cut to its first `columns` cells and re-joined as "| a | b | ... |".
std::vector<std::string> TableRows(const std::string& md, std::size_t columns) {
  std::vector<std::string> rows;
  std::istringstream in(md);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (!inside && line.rfind("| id |", 0) != 0) continue;
    if (line.empty() || line[0] != '|') break;
    inside = true;
    // Cells are separated by " | " (escaped pipes inside cells read "\|", without spaces).
    std::vector<std::string> cells;
    std::string body = line.substr(2, line.size() - 4);  // without the leading "| " and " |"
    for (std::size_t p = 0;;) {
      const std::size_t q = body.find(" | ", p);
      cells.push_back(body.substr(p, q == std::string::npos ? std::string::npos : q - p));
      if (q == std::string::npos) break;
      p = q + 3;
    }
    std::string out = "|";
    for (std::size_t c = 0; c < columns && c < cells.size(); ++c) out += " " + cells[c] + " |";
    rows.push_back(out);
  }
  return rows;
}

TEST(BatchDocs, ExampleTableInDocsIsWhatTheShippedExampleProduces) {
  const std::string doc = ReadText(kSrc + "/docs/batch.md");
  const std::string begin = "<!-- batch-example-table:begin -->\n";
  const std::string end = "<!-- batch-example-table:end -->";
  const std::size_t b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  const std::vector<std::string> documented = TableRows(doc.substr(b + begin.size(), e - b), 6);
  ASSERT_EQ(documented.size(), 2u + 22u);  // header, separator, 22 candidates

  TempDir d("batch_docs");
  const RunResult r = RunCli("batch " + kSrc + "/scenarios/batch-example.jsonl --base " + kSrc +
                             "/scenarios/paper-l1000.json --out " + (d.path / "out").string());
  ASSERT_EQ(r.code, 2) << r.err;  // the example holds one malformed candidate: an error row
  const std::vector<std::string> produced = TableRows(ReadText(d.path / "out/batch-report.md"), 6);
  EXPECT_EQ(produced, documented);
}

}  // namespace
}  // namespace acsroute
