// End-to-end tests of `acsroute schema`: stdout and --out give the same draft-07 schema, an
// output directory that does not exist is refused (exit 2), --help names the exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "test_util.hpp"

namespace {

using acsroute::testing::RunCli;
using acsroute::testing::RunResult;

TEST(SchemaCommand, PrintsADraft07SchemaOnStdout) {
  const RunResult r = RunCli("schema");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const nlohmann::json schema = nlohmann::json::parse(r.out);
  EXPECT_EQ(schema["$schema"], "http://json-schema.org/draft-07/schema#");
  EXPECT_EQ(schema["title"], "acsroute scenario");
  EXPECT_TRUE(schema["properties"].contains("satellite"));
  // Pretty-printed, two spaces.
  EXPECT_EQ(r.out.rfind("{\n  \"$schema\": ", 0), 0u) << r.out.substr(0, 40);
}

TEST(SchemaCommand, OutWritesTheSameTextAsStdout) {
  acsroute::test_util::TempDir dir("schema_cmd");
  const std::filesystem::path out = dir.path / "scenario.schema.json";
  const RunResult r = RunCli("schema --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(acsroute::test_util::ReadText(out), RunCli("schema").out);
}

TEST(SchemaCommand, MissingOutputDirectoryIsBadInput) {
  acsroute::test_util::TempDir dir("schema_cmd_missing");
  const std::string out = (dir.path / "no-such-dir" / "s.json").string();
  const RunResult r = RunCli("schema --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(out + ": --out: the directory does not exist"), std::string::npos) << r.err;
}

TEST(SchemaCommand, HelpNamesExitCodesAndAnExample) {
  const RunResult r = RunCli("schema --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Exit codes: 0 the schema was written"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("acsroute schema --out scenario.schema.json"), std::string::npos);
}

}  // namespace
