#include "acsroute/batch/batch_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

#include "acsroute/io/provenance.hpp"

namespace acsroute {

namespace {

// Feasible with less than this margin on some hard check: shown amber, "marginal".
constexpr double kMarginalMargin = 0.05;

std::string Num(const std::optional<double>& v, const char* unit = "") {
  return v ? FormatQuantity(*v, unit) : "-";
}

ReportStatus RowStatus(const BatchRow& r) {
  if (r.verdict != "feasible") return ReportStatus::kFail;
  if (r.min_hard_margin && *r.min_hard_margin < kMarginalMargin) return ReportStatus::kWarn;
  return ReportStatus::kOk;
}

}  // namespace

ReportDocument BuildBatchReport(const BatchOutcome& o, const BatchReportInfo& info) {
  ReportDocument doc;
  doc.title = "Batch feasibility report";
  doc.wide = true;  // ten columns with sentences in the last: a 1400 px page
  doc.subtitle =
      info.base.empty() ? info.routes : fmt::format("{} over {}", info.routes, info.base);
  doc.provenance = ProvenanceLine({{"route set", info.routes, info.routes_sha256},
                                   {"base scenario", info.base, info.base_sha256}});
  std::size_t marginal = 0;
  for (const BatchRow& r : o.rows)
    if (RowStatus(r) == ReportStatus::kWarn) ++marginal;
  doc.verdict = fmt::format(
      "{} candidates: {} feasible ({} marginal, hard-check margin below {} %), {} infeasible, {} "
      "geometry failures, {} errors.",
      o.rows.size(), o.feasible, marginal, FormatNumber(100 * kMarginalMargin), o.infeasible,
      o.geometry, o.errors);
  if (o.missing > 0)
    doc.verdict +=
        fmt::format(" {} candidates of the set are missing (a partial merge).", o.missing);
  // The batch ran: errors are red, anything short of comfortably feasible (or complete) amber.
  if (o.errors > 0)
    doc.verdict_status = ReportStatus::kFail;
  else if (o.infeasible + o.geometry + marginal + o.missing > 0)
    doc.verdict_status = ReportStatus::kWarn;
  else
    doc.verdict_status = o.rows.empty() ? ReportStatus::kNone : ReportStatus::kOk;

  ReportSection summary{"summary", "Summary", {}};
  ReportKeyValues kv;
  kv.items = {{"route set", info.routes},
              {"base scenario", info.base.empty() ? "none (full scenarios)" : info.base},
              {"shard", fmt::format("{}/{}", info.shard.index, info.shard.count)},
              {"candidates", std::to_string(o.rows.size())}};
  if (o.merged_from.empty()) {
    kv.items.push_back({"computed in this run", std::to_string(o.computed)});
    kv.items.push_back({"taken from results.jsonl (--resume)", std::to_string(o.resumed)});
  } else {
    std::string dirs;
    for (const std::string& d : o.merged_from) dirs += (dirs.empty() ? "" : ", ") + d;
    kv.items.push_back(
        {"merged from", fmt::format("{} shard directories: {}", o.merged_from.size(), dirs)});
    if (o.missing > 0)
      kv.items.push_back({"missing (in no shard directory)", std::to_string(o.missing)});
  }
  kv.items.insert(kv.items.end(), {{"feasible", std::to_string(o.feasible)},
                                   {"infeasible", std::to_string(o.infeasible)},
                                   {"geometry failures", std::to_string(o.geometry)},
                                   {"errors", std::to_string(o.errors)}});
  summary.blocks.emplace_back(std::move(kv));
  summary.blocks.emplace_back(ReportParagraph{
      "Margins are those of the feasibility screen's hard checks (docs/feasibility.md): limit / "
      "value - 1 for upper limits (torque, momentum, off-nadir), value / limit - 1 for lower "
      "limits (sin zeta); negative is violated. The binding check is the one with the smallest "
      "margin. Predicted values are the analytic bounds at the gains (docs/tuning.md), simulated "
      "values the closed-loop confirmation (docs/simulation.md).",
      ReportStatus::kNone});
  doc.sections.push_back(std::move(summary));

  ReportSection cands{"candidates", "Candidates", {}};
  ReportTable t;
  t.caption =
      "One row per candidate, tightest first: sorted by the smallest margin of the wheel "
      "checks (torque, momentum), then by id; candidates without wheel checks (geometry "
      "failures, errors) last." +
      std::string(info.reports ? " Each id links to the candidate's own report." : "");
  t.header = {"id",
              "verdict",
              "ACS margin",
              "ACS binding",
              "geometry margin",
              "geometry binding",
              "gains k_a / k_omega",
              "displacement predicted / simulated",
              "dV along / cross simulated",
              "reasons / error"};
  std::vector<const BatchRow*> order;
  for (const BatchRow& r : o.rows) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const BatchRow* a, const BatchRow* b) {
    if (a->min_acs_margin.has_value() != b->min_acs_margin.has_value())
      return a->min_acs_margin.has_value();
    if (a->min_acs_margin && *a->min_acs_margin != *b->min_acs_margin)
      return *a->min_acs_margin < *b->min_acs_margin;
    if ((a->verdict == "error") != (b->verdict == "error")) return b->verdict == "error";
    if (a->id != b->id) return a->id < b->id;
    return a->index < b->index;
  });
  const auto pair = [](const std::string& x, const std::string& y) {
    return x == "-" && y == "-" ? std::string("-") : x + " / " + y;
  };
  for (const BatchRow* rp : order) {
    const BatchRow& r = *rp;
    std::string why = r.error;
    for (const std::string& s : r.reasons) why += (why.empty() ? "" : "; ") + s;
    const std::string gains =
        r.gains_source.empty()
            ? std::string("-")
            : fmt::format("{} ({})", pair(Num(r.k_a, "N m"), Num(r.k_omega, "N m s")),
                          r.gains_source);
    t.rows.push_back({r.id, r.verdict, FormatMargin(r.min_acs_margin),
                      r.acs_binding_check.empty() ? "-" : r.acs_binding_check,
                      FormatMargin(r.min_geometry_margin),
                      r.geometry_binding_check.empty() ? "-" : r.geometry_binding_check, gains,
                      pair(Num(r.predicted_max_displacement, "m"), Num(r.max_displacement, "m")),
                      pair(Num(r.max_dV_along, "m/s"), Num(r.max_dV_cross, "m/s")),
                      why.empty() ? "-" : why});
    t.row_status.push_back(RowStatus(r));
    // The candidate's report, where --reports wrote one (an error row has none).
    t.row_links.push_back(info.reports && r.verdict != "error"
                              ? "reports/" + ReportFileStem(r.id, r.index)
                              : std::string());
  }
  cands.blocks.emplace_back(std::move(t));
  doc.sections.push_back(std::move(cands));
  doc.footer =
      "acsroute batch; results.jsonl and summary.csv hold the same rows "
      "with full precision";
  return doc;
}

void WriteBatchReport(const BatchOutcome& outcome, const BatchReportInfo& info,
                      const std::filesystem::path& dir) {
  const ReportDocument doc = BuildBatchReport(outcome, info);
  WriteHtmlReport(doc, dir / "batch-report.html");
  WriteMarkdownReport(doc, dir / "batch-report.md");
}

}  // namespace acsroute
