#include <fmt/format.h>

#include "acsroute/io/atomic_file.hpp"
#include "acsroute/io/scenario_schema.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace acsroute::cli {

void SetupSchema(CLI::App& app, SchemaOptions& opt) {
  app.add_option("--out", opt.out,
                 "write the schema to this file (replaced atomically) instead of printing it");
}

int RunSchema(const SchemaOptions& opt) {
  const std::string text = ScenarioSchemaText();
  if (opt.out.empty()) {
    fmt::print("{}", text);
    return kOk;
  }
  CheckOutputDirectory(opt.out, "--out");
  WriteFileAtomic(opt.out, text);
  return kOk;
}

}  // namespace acsroute::cli
