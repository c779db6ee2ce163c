#pragma once
/// @file batch_report.hpp
/// The batch report (issue 6): one row per candidate of a batch run (verdict, margin, binding
/// check, gains, predicted and simulated pointing and blur, reasons or error), sorted as
/// summary.csv, rendered as HTML and Markdown with report.hpp. Layer: io/report.

#include <filesystem>
#include <string>

#include "acsroute/batch/batch.hpp"
#include "acsroute/report/report.hpp"

namespace acsroute {

/// What the report names: the route set and base files as given, and the shard.
struct BatchReportInfo {
  std::string routes;  ///< ROUTES as given
  std::string base;    ///< --base as given ("" if none)
  Shard shard;
  std::string routes_sha256;  ///< SHA-256 of the route set read (RouteSet::sha256; "" unknown)
  std::string base_sha256;    ///< SHA-256 of the base scenario read ("" if none or unknown)
  /// DIR/reports/ID.{html,md} were written (--reports): each row links to its own.
  bool reports = false;
};

/// The report document: title, verdict sentence (counts), a summary key-value list, the table
/// of candidates (rows coloured ok = feasible with min_hard_margin >= 5%, warn = feasible with
/// less, fail = infeasible, geometry or error) and a note on how to read the margins.
ReportDocument BuildBatchReport(const BatchOutcome& outcome, const BatchReportInfo& info);

/// Writes DIR/batch-report.html and DIR/batch-report.md (atomically; report.hpp). Throws
/// std::runtime_error naming the file on a write failure.
void WriteBatchReport(const BatchOutcome& outcome, const BatchReportInfo& info,
                      const std::filesystem::path& dir);

}  // namespace acsroute
