// The outputs of `acsroute batch` (docs/batch.md "Outputs"): a results.jsonl line per candidate
// (and back, for --resume) and the sorted summary.csv.
#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "acsroute/batch/batch.hpp"
#include "acsroute/io/csv.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_number.hpp"
#include "acsroute/io/scenario.hpp"

namespace acsroute {

using nlohmann::json;

namespace {

// The fields of a row that may be absent (null in results.jsonl) and their keys: the one list
// BatchRowJson writes and BatchRowFromJson reads.
constexpr std::pair<const char*, std::optional<double> BatchRow::*> kNumbers[] = {
    {"min_hard_margin", &BatchRow::min_hard_margin},
    {"k_a_Nm", &BatchRow::k_a},
    {"k_omega_Nms", &BatchRow::k_omega},
    {"predicted_max_displacement_m", &BatchRow::predicted_max_displacement},
    {"predicted_max_image_velocity_error_along_m_s", &BatchRow::predicted_max_dV_along},
    {"predicted_max_image_velocity_error_cross_m_s", &BatchRow::predicted_max_dV_cross},
    {"max_displacement_m", &BatchRow::max_displacement},
    {"max_image_velocity_error_along_m_s", &BatchRow::max_dV_along},
    {"max_image_velocity_error_cross_m_s", &BatchRow::max_dV_cross},
    {"saturated_fraction", &BatchRow::saturated_fraction}};
// Text fields written as null when empty.
constexpr std::pair<const char*, std::string BatchRow::*> kTexts[] = {
    {"error", &BatchRow::error},
    {"binding_check", &BatchRow::binding_check},
    {"gains_source", &BatchRow::gains_source}};

}  // namespace

json BatchRowJson(const BatchRow& row) {
  json j;
  j["id"] = row.id;
  j["index"] = row.index;
  j["status"] = row.ok ? "ok" : "error";
  j["verdict"] = row.verdict;
  j["reasons"] = row.reasons;
  for (const auto& [key, member] : kNumbers)
    j[key] = row.*member ? detail::JsonNumber(*(row.*member)) : json();
  for (const auto& [key, member] : kTexts)
    j[key] = (row.*member).empty() ? json() : json(row.*member);
  j["result"] = row.detail;
  return j;
}

BatchRow BatchRowFromJson(const json& j, const std::string& file) {
  if (!j.is_object()) throw InputError(file, "", "a result object", DescribeJsonValue(j));
  const auto need = [&](const char* key) -> const json& {
    if (!j.contains(key))
      throw InputError(file, "", fmt::format("key '{}' (required)", key), "nothing");
    return j.at(key);
  };
  const auto text = [&](const char* key) -> std::string {
    const json& v = need(key);
    if (v.is_null()) return "";
    if (!v.is_string()) throw InputError(file, key, "a string or null", DescribeJsonValue(v));
    return v.get<std::string>();
  };
  BatchRow row;
  row.id = text("id");
  if (row.id.empty())
    throw InputError(file, "id", "a non-empty string", DescribeJsonValue(j["id"]));
  const json& index = need("index");
  if (!index.is_number_unsigned())
    throw InputError(file, "index", "a non-negative integer", DescribeJsonValue(index));
  row.index = index.get<std::size_t>();
  const std::string status = text("status");
  if (status != "ok" && status != "error")
    throw InputError(file, "status", "\"ok\" or \"error\"", DescribeJsonValue(j["status"]));
  row.ok = status == "ok";
  row.verdict = text("verdict");
  const json& reasons = need("reasons");
  if (!reasons.is_array())
    throw InputError(file, "reasons", "an array of strings", DescribeJsonValue(reasons));
  for (std::size_t i = 0; i < reasons.size(); ++i) {
    if (!reasons[i].is_string())
      throw InputError(file, fmt::format("reasons[{}]", i), "a string",
                       DescribeJsonValue(reasons[i]));
    row.reasons.push_back(reasons[i].get<std::string>());
  }
  for (const auto& [key, member] : kNumbers) {
    const json& v = need(key);
    if (!v.is_null() && !v.is_number())
      throw InputError(file, key, "a number or null", DescribeJsonValue(v));
    if (!v.is_null()) row.*member = v.get<double>();
  }
  for (const auto& [key, member] : kTexts) row.*member = text(key);
  row.detail = need("result");
  return row;
}

void StripTimings(json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      if (k == "time_s" || k == "wall_time_s" || k.rfind("timing_", 0) == 0)
        it = j.erase(it);
      else {
        StripTimings(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (json& v : j) StripTimings(v);
  }
}

namespace {

int VerdictRank(const std::string& v) {
  if (v == "feasible") return 0;
  if (v == "infeasible") return 1;
  if (v == "geometry") return 2;
  return 3;
}

}  // namespace

void SortBatchRows(std::vector<BatchRow>& rows) {
  std::sort(rows.begin(), rows.end(), [](const BatchRow& a, const BatchRow& b) {
    const int ra = VerdictRank(a.verdict), rb = VerdictRank(b.verdict);
    if (ra != rb) return ra < rb;
    if (a.min_hard_margin.has_value() != b.min_hard_margin.has_value())
      return a.min_hard_margin.has_value();
    if (a.min_hard_margin && *a.min_hard_margin != *b.min_hard_margin)
      return *a.min_hard_margin > *b.min_hard_margin;
    if (a.id != b.id) return a.id < b.id;
    return a.index < b.index;
  });
}

std::string BatchSummaryCsv(const std::vector<BatchRow>& rows) {
  std::string out =
      CsvRow({"id", "index", "verdict", "min_hard_margin", "binding_check", "gains_source",
              "k_a_Nm", "k_omega_Nms", "predicted_max_displacement_m", "max_displacement_m",
              "max_image_velocity_error_along_m_s", "max_image_velocity_error_cross_m_s",
              "saturated_fraction", "reasons", "error"});
  for (const BatchRow& r : rows) {
    std::string reasons;
    for (std::size_t i = 0; i < r.reasons.size(); ++i) reasons += (i ? "; " : "") + r.reasons[i];
    out += CsvRow({r.id, CsvInteger(static_cast<std::int64_t>(r.index)), r.verdict,
                   CsvNumber(r.min_hard_margin), r.binding_check, r.gains_source, CsvNumber(r.k_a),
                   CsvNumber(r.k_omega), CsvNumber(r.predicted_max_displacement),
                   CsvNumber(r.max_displacement), CsvNumber(r.max_dV_along),
                   CsvNumber(r.max_dV_cross), CsvNumber(r.saturated_fraction), reasons, r.error});
  }
  return out;
}

}  // namespace acsroute
