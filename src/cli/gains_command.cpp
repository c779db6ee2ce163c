#include <fmt/format.h>

#include "acsroute/batch/gain_table.hpp"
#include "acsroute/io/atomic_file.hpp"
#include "acsroute/io/progress.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace acsroute::cli {

void SetupGains(CLI::App& app, GainsOptions& opt) {
  app.add_option("SWEEP", opt.sweep, "sweep JSON file (docs/gains.md)")->required();
  app.add_option("--csv", opt.csv, "write the table as CSV");
  app.add_option("--md", opt.md, "write the table as Markdown");
  app.add_option("--json", opt.json, "write the table as JSON");
  app.add_option("--threads", opt.threads, "worker threads (0: all cores; at most 256)")
      ->check(IntegerIn(kThreadsRange));
  AddWorkersOption(app, opt.workers);
}

int RunGains(const GainsOptions& opt) {
  const Sweep sw = LoadSweep(opt.sweep);
  std::vector<GainRow> rows;
  {
    // done/total, rate, ETA on stderr when it is a terminal; quiet in logs and pipes.
    ProgressBar bar("gains", sw.cells(), ProgressBar::StderrIsTerminal());
    rows = RunGainTable(
        sw, opt.threads, [&] { bar.Advance(); }, opt.workers == "process");
  }
  if (!opt.csv.empty()) WriteFileAtomic(opt.csv, GainTableCsv(sw, rows));
  if (!opt.md.empty()) WriteFileAtomic(opt.md, GainTableMarkdown(sw, rows));
  if (!opt.json.empty()) WriteFileAtomic(opt.json, GainTableJson(sw, rows).dump(2) + "\n");
  if (opt.csv.empty() && opt.md.empty() && opt.json.empty())
    fmt::print("{}", GainTableMarkdown(sw, rows));
  bool any_error = false, any_infeasible = false;
  for (const GainRow& r : rows) {
    any_error |= !r.ok;
    any_infeasible |= r.ok && r.verdict != "feasible";
  }
  fmt::print(stderr, "{} cells: {} errors, {} not feasible\n", rows.size(),
             std::count_if(rows.begin(), rows.end(), [](const GainRow& r) { return !r.ok; }),
             std::count_if(rows.begin(), rows.end(),
                           [](const GainRow& r) { return r.ok && r.verdict != "feasible"; }));
  return any_error ? kBadInput : (any_infeasible ? kInfeasible : kOk);
}

}  // namespace acsroute::cli
