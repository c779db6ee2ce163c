#include "acsroute/batch/batch.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "acsroute/analysis/feasibility.hpp"
#include "acsroute/io/feasibility_io.hpp"
#include "acsroute/io/geojson.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_number.hpp"
#include "acsroute/io/pipeline_io.hpp"
#include "acsroute/io/progress.hpp"
#include "acsroute/report/feasibility_report.hpp"

namespace acsroute {

using nlohmann::json;

namespace {

constexpr double kDeg = 180.0 / M_PI;

// Where an entry is, for messages: the full form names the file ("r.jsonl:line 7"), the short
// form is used inside another entry's message ("also line 3").
struct Where {
  std::string full, brief;
};

std::string TrimmedView(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// The base's route is replaced, not merged, by an entry's route of another type: the keys of one
// route type do not apply to another (RFC 7386 would keep e.g. alpha_rad next to points_deg).
void ApplyEntry(json& doc, json patch) {
  if (patch.contains("route") && patch["route"].is_object() && patch["route"].contains("type") &&
      doc.contains("route") && doc["route"].is_object() &&
      doc["route"].value("type", json()) != patch["route"]["type"]) {
    doc["route"] = json::object();
  }
  doc.merge_patch(patch);
}

BatchCandidate MakeCandidate(const json& entry, std::size_t index, const Where& where,
                             const json& base) {
  BatchCandidate c;
  c.index = index;
  c.id = fmt::format("#{}", index);
  c.location = where.full;
  if (!entry.is_object()) {
    c.location = fmt::format("{} (id {})", where.full, c.id);
    c.error = InputError(c.location, "",
                         "an object (a scenario, or an \"id\" and scenario keys over the base)",
                         DescribeJsonValue(entry))
                  .what();
    return c;
  }
  json patch = entry;
  if (entry.contains("id")) {
    const json& id = entry.at("id");
    if (id.is_string() && !id.get<std::string>().empty())
      c.id = id.get<std::string>();
    else if (id.is_number_integer())
      c.id = id.dump();
    else {
      c.location = fmt::format("{} (id {})", where.full, c.id);
      c.error = InputError(c.location, "id", "a non-empty string or an integer",
                           id.is_string() ? "an empty string" : DescribeJsonValue(id))
                    .what();
      return c;
    }
    patch.erase("id");
  }
  c.location = fmt::format("{} (id {})", where.full, c.id);
  json doc = base.is_object() ? base : json::object();
  const bool named = patch.contains("name");
  ApplyEntry(doc, std::move(patch));
  if (!named) doc["name"] = c.id;
  c.scenario = std::move(doc);
  return c;
}

// "FILE: invalid JSON at line 1, column C: ..." of a one-line text: the line number is the
// entry's, already in FILE.
std::string OneLineJsonError(std::string msg) {
  const std::string from = "invalid JSON at line 1, column ";
  if (const auto p = msg.find(from); p != std::string::npos)
    msg.replace(p, from.size(), "invalid JSON at column ");
  return msg;
}

RouteSet ParseJsonLines(const std::string& text, const std::string& file, const json& base,
                        std::vector<Where>& wheres) {
  RouteSet set;
  set.format = "jsonl";
  std::istringstream in(text);
  std::string line;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    if (TrimmedView(line).empty()) continue;
    const std::size_t index = set.candidates.size();
    const Where where{fmt::format("{}:line {}", file, line_no), fmt::format("line {}", line_no)};
    json entry;
    try {
      entry = ParseJsonText(line, where.full);
    } catch (const InputError& e) {
      BatchCandidate c;
      c.index = index;
      c.id = fmt::format("#{}", index);
      c.location = fmt::format("{} (id {})", where.full, c.id);
      // The message starts with where.full; name the candidate as every other message does.
      c.error = c.location + OneLineJsonError(e.what()).substr(where.full.size());
      set.candidates.push_back(std::move(c));
      wheres.push_back(where);
      continue;
    }
    set.candidates.push_back(MakeCandidate(entry, index, where, base));
    wheres.push_back(where);
  }
  return set;
}

RouteSet ParseFeatureCollection(const json& doc, const std::string& file, const json& base,
                                std::vector<Where>& wheres) {
  if (!base.is_object())
    throw InputError::Detail(file, "",
                             "a GeoJSON route set needs --base SCENARIO (its features give only "
                             "the routes)");
  const std::vector<NamedLineString> lines = ParseGeoJsonFeatureCollection(doc, file);
  // The features' positions in the file, in the order ParseGeoJsonFeatureCollection returns them.
  std::vector<std::size_t> feature_index;
  const json& features = doc.at("features");
  for (std::size_t i = 0; i < features.size(); ++i) {
    const json& g = features[i].at("geometry");
    if (g.is_object() && g.contains("type") && g.at("type") == "LineString")
      feature_index.push_back(i);
  }
  RouteSet set;
  set.format = "geojson";
  for (std::size_t k = 0; k < lines.size(); ++k) {
    json points = json::array();
    for (const LatLon& p : lines[k].waypoints) points.push_back({p.lat * kDeg, p.lon * kDeg});
    json entry = {{"id", lines[k].id},
                  {"route", {{"type", "waypoints"}, {"points_deg", std::move(points)}}}};
    const Where where{fmt::format("{}:features[{}]", file, feature_index[k]),
                      fmt::format("features[{}]", feature_index[k])};
    set.candidates.push_back(MakeCandidate(entry, k, where, base));
    wheres.push_back(where);
  }
  return set;
}

}  // namespace

RouteSet ParseRouteSet(const std::string& text, const std::string& file, const json& base) {
  const std::string trimmed = TrimmedView(text);
  std::vector<Where> wheres;
  RouteSet set;
  if (trimmed.empty()) {
    throw InputError(file, "",
                     "a route set (a JSON array, JSON Lines or a GeoJSON FeatureCollection)",
                     "an empty file");
  } else if (trimmed.front() == '[') {
    const json doc = ParseJsonText(text, file);
    if (!doc.is_array())
      throw InputError(file, "", "a JSON array of candidates", DescribeJsonValue(doc));
    set.format = "array";
    for (std::size_t i = 0; i < doc.size(); ++i) {
      const Where where{fmt::format("{}[{}]", file, i), fmt::format("[{}]", i)};
      set.candidates.push_back(MakeCandidate(doc[i], i, where, base));
      wheres.push_back(where);
    }
  } else {
    // One document (a FeatureCollection, or a single entry spread over lines) or JSON Lines.
    std::optional<json> whole;
    try {
      whole = ParseJsonText(text, file);
    } catch (const InputError&) {
    }
    if (whole && whole->is_object() && whole->value("type", json()) == "FeatureCollection") {
      set = ParseFeatureCollection(*whole, file, base, wheres);
    } else if (whole && trimmed.find('\n') != std::string::npos) {
      set.format = "jsonl";
      const Where where{fmt::format("{}:line 1", file), "line 1"};
      set.candidates.push_back(MakeCandidate(*whole, 0, where, base));
      wheres.push_back(where);
    } else {
      set = ParseJsonLines(text, file, base, wheres);
    }
  }
  if (set.candidates.empty()) throw InputError(file, "", "at least one candidate", "none");
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < set.candidates.size(); ++i) {
    const auto [it, inserted] = seen.emplace(set.candidates[i].id, i);
    if (!inserted)
      throw InputError(
          wheres[i].full, "id", "a unique id",
          fmt::format("\"{}\" (also {})", set.candidates[i].id, wheres[it->second].brief));
  }
  return set;
}

RouteSet ReadRouteSet(const std::filesystem::path& routes,
                      const std::optional<std::filesystem::path>& base_path) {
  json base;
  if (base_path) {
    base = ReadJsonFile(*base_path);
    if (!base.is_object())
      throw InputError(base_path->string(), "", "a scenario (a JSON object)",
                       DescribeJsonValue(base));
    if (base.contains("route") && base["route"].is_object() && base["route"].contains("file") &&
        base["route"]["file"].is_string()) {
      const std::filesystem::path f = base["route"]["file"].get<std::string>();
      if (f.is_relative() && !f.empty())
        base["route"]["file"] = (base_path->parent_path() / f).lexically_normal().string();
    }
  }
  const std::string file = routes.string();
  std::error_code ec;
  if (std::filesystem::is_directory(routes, ec))
    throw InputError::Detail(file, "", "cannot open file (it is a directory)");
  std::ifstream in(routes, std::ios::binary);
  if (!in) throw InputError::Detail(file, "", "cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError::Detail(file, "", "cannot read file");
  return ParseRouteSet(text.str(), file, base);
}

Shard ParseShard(const std::string& text) {
  const auto bad = [&] {
    return InputError("--shard", "", "I/N with integers 0 <= I < N", fmt::format("\"{}\"", text));
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) throw bad();
  const auto digits = [](const std::string& s) {
    return !s.empty() && s.size() <= 9 &&
           std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  };
  const std::string i = text.substr(0, slash), n = text.substr(slash + 1);
  if (!digits(i) || !digits(n)) throw bad();
  Shard s{std::stoul(i), std::stoul(n)};
  if (s.count == 0 || s.index >= s.count) throw bad();
  return s;
}

namespace {

json OptionalNumber(const std::optional<double>& v) { return v ? detail::JsonNumber(*v) : json(); }
json OptionalText(const std::string& s) { return s.empty() ? json() : json(s); }

}  // namespace

json BatchRowJson(const BatchRow& row) {
  json j;
  j["id"] = row.id;
  j["index"] = row.index;
  j["status"] = row.ok ? "ok" : "error";
  j["verdict"] = row.verdict;
  j["error"] = OptionalText(row.error);
  j["reasons"] = row.reasons;
  j["min_hard_margin"] = OptionalNumber(row.min_hard_margin);
  j["binding_check"] = OptionalText(row.binding_check);
  j["gains_source"] = OptionalText(row.gains_source);
  j["k_a_Nm"] = OptionalNumber(row.k_a);
  j["k_omega_Nms"] = OptionalNumber(row.k_omega);
  j["predicted_max_displacement_m"] = OptionalNumber(row.predicted_max_displacement);
  j["predicted_max_image_velocity_error_along_m_s"] = OptionalNumber(row.predicted_max_dV_along);
  j["predicted_max_image_velocity_error_cross_m_s"] = OptionalNumber(row.predicted_max_dV_cross);
  j["max_displacement_m"] = OptionalNumber(row.max_displacement);
  j["max_image_velocity_error_along_m_s"] = OptionalNumber(row.max_dV_along);
  j["max_image_velocity_error_cross_m_s"] = OptionalNumber(row.max_dV_cross);
  j["saturated_fraction"] = OptionalNumber(row.saturated_fraction);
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
  const auto number = [&](const char* key) -> std::optional<double> {
    const json& v = need(key);
    if (v.is_null()) return std::nullopt;
    if (!v.is_number()) throw InputError(file, key, "a number or null", DescribeJsonValue(v));
    return v.get<double>();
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
  row.error = text("error");
  const json& reasons = need("reasons");
  if (!reasons.is_array())
    throw InputError(file, "reasons", "an array of strings", DescribeJsonValue(reasons));
  for (std::size_t i = 0; i < reasons.size(); ++i) {
    if (!reasons[i].is_string())
      throw InputError(file, fmt::format("reasons[{}]", i), "a string",
                       DescribeJsonValue(reasons[i]));
    row.reasons.push_back(reasons[i].get<std::string>());
  }
  row.min_hard_margin = number("min_hard_margin");
  row.binding_check = text("binding_check");
  row.gains_source = text("gains_source");
  row.k_a = number("k_a_Nm");
  row.k_omega = number("k_omega_Nms");
  row.predicted_max_displacement = number("predicted_max_displacement_m");
  row.predicted_max_dV_along = number("predicted_max_image_velocity_error_along_m_s");
  row.predicted_max_dV_cross = number("predicted_max_image_velocity_error_cross_m_s");
  row.max_displacement = number("max_displacement_m");
  row.max_dV_along = number("max_image_velocity_error_along_m_s");
  row.max_dV_cross = number("max_image_velocity_error_cross_m_s");
  row.saturated_fraction = number("saturated_fraction");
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

// Smallest margin of the hard checks and its check's name. "span" (the reference covers the
// requested span) is pass/fail, its margin 0 whenever it passes, so it would always bind.
void FillMargins(BatchRow& row, const std::vector<Check>& checks) {
  for (const Check& c : checks) {
    if (!c.hard || !c.margin || !std::isfinite(*c.margin) || c.name == "span") continue;
    if (!row.min_hard_margin || *c.margin < *row.min_hard_margin) {
      row.min_hard_margin = *c.margin;
      row.binding_check = c.name;
    }
  }
}

}  // namespace

CandidateEvaluator CheckOnlyEvaluator() {
  return [](const Scenario& sc, const BatchCandidate&) {
    const ReferenceGenerator gen = sc.reference_generator();
    const FeasibilityResult r = CheckFeasibility(gen, sc.reference_options(), sc.mission.spacecraft,
                                                 sc.mission.disturbances, FeasibilityOptions{});
    BatchRow row;
    row.verdict = r.geometry_failure ? "geometry" : (r.feasible ? "feasible" : "infeasible");
    row.reasons = r.reasons;
    FillMargins(row, r.checks);
    row.detail = FeasibilityJson(sc, r);
    return row;
  };
}

std::string ReportFileStem(const std::string& id, std::size_t index) {
  std::string stem = id;
  bool changed = stem.empty() || stem.front() == '.';
  for (char& c : stem) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    if (!keep) {
      c = '_';
      changed = true;
    }
  }
  if (!stem.empty() && stem.front() == '.') stem.front() = '_';
  return changed ? fmt::format("{}-{}", stem, index) : stem;
}

CandidateEvaluator PipelineEvaluator(const PipelineOptions& pipeline_options,
                                     const std::optional<std::filesystem::path>& report_dir) {
  PipelineOptions options = pipeline_options;
  if (report_dir) options.keep_series = true;  // the report plots the simulated series
  return [options, report_dir](const Scenario& sc, const BatchCandidate& candidate) {
    const PipelineResult r = RunPipeline(sc, options);
    if (report_dir) {
      const ReportDocument doc = BuildFeasibilityReport(sc, r);
      const std::filesystem::path stem =
          *report_dir / ReportFileStem(candidate.id, candidate.index);
      WriteHtmlReport(doc, stem.string() + ".html");
      WriteMarkdownReport(doc, stem.string() + ".md");
    }
    BatchRow row;
    row.verdict = r.verdict;
    row.reasons = r.reasons;
    FillMargins(row, r.check.checks);
    // Gains only where they were used: a geometry failure stops before design and confirmation.
    if (r.gains_source != "none" && (r.tuning || r.simulation)) {
      row.gains_source = r.gains_source;
      row.k_a = r.control.k_a;
      row.k_omega = r.control.k_omega;
    }
    if (r.predicted) {
      row.predicted_max_displacement = r.predicted->max_displacement;
      row.predicted_max_dV_along = r.predicted->max_dV_along;
      row.predicted_max_dV_cross = r.predicted->max_dV_cross;
    }
    if (r.simulation) {
      row.max_displacement = r.simulation->max_displacement;
      row.max_dV_along = r.simulation->max_dV_along;
      row.max_dV_cross = r.simulation->max_dV_cross;
      row.saturated_fraction = r.simulation->saturated_fraction;
    }
    row.detail = PipelineResultJson(sc, r, /*timing=*/false);
    return row;
  };
}

BatchRow EvaluateCandidate(const BatchCandidate& candidate, const std::filesystem::path& base_dir,
                           const CandidateEvaluator& evaluate) {
  BatchRow row;
  try {
    if (!candidate.error.empty()) {
      row.error = candidate.error;
    } else {
      const Scenario sc = ParseScenario(candidate.scenario, candidate.location, base_dir);
      row = evaluate(sc, candidate);
    }
  } catch (const std::exception& e) {
    row = BatchRow{};
    row.error = e.what();
    if (row.error.rfind(candidate.location, 0) != 0)
      row.error = fmt::format("{}: {}", candidate.location, row.error);
  } catch (...) {
    row = BatchRow{};
    row.error = fmt::format("{}: unknown failure", candidate.location);
  }
  row.id = candidate.id;
  row.index = candidate.index;
  row.ok = row.error.empty();
  if (!row.ok) {
    const std::string error = std::move(row.error);
    row = BatchRow{};
    row.id = candidate.id;
    row.index = candidate.index;
    row.error = error;
    row.verdict = "error";
  }
  StripTimings(row.detail);
  return row;
}

namespace {

int VerdictRank(const std::string& v) {
  if (v == "feasible") return 0;
  if (v == "infeasible") return 1;
  if (v == "geometry") return 2;
  return 3;
}

// RFC 4180 field: quoted when it holds a comma, a quote or a line break.
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}
std::string CsvNumber(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? fmt::format("{}", *v) : "";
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
      "id,index,verdict,min_hard_margin,binding_check,gains_source,k_a_Nm,k_omega_Nms,"
      "predicted_max_displacement_m,max_displacement_m,max_image_velocity_error_along_m_s,"
      "max_image_velocity_error_cross_m_s,saturated_fraction,reasons,error\n";
  for (const BatchRow& r : rows) {
    std::string reasons;
    for (std::size_t i = 0; i < r.reasons.size(); ++i) reasons += (i ? "; " : "") + r.reasons[i];
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", CsvField(r.id), r.index,
                       r.verdict, CsvNumber(r.min_hard_margin), CsvField(r.binding_check),
                       r.gains_source, CsvNumber(r.k_a), CsvNumber(r.k_omega),
                       CsvNumber(r.predicted_max_displacement), CsvNumber(r.max_displacement),
                       CsvNumber(r.max_dV_along), CsvNumber(r.max_dV_cross),
                       CsvNumber(r.saturated_fraction), CsvField(reasons), CsvField(r.error));
  }
  return out;
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".partial";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw InputError::Detail(path.string(), "", "cannot open file for writing");
  const bool short_write = std::fwrite(content.data(), 1, content.size(), f) != content.size();
  const bool bad = std::ferror(f) != 0;
  if (std::fclose(f) != 0 || bad || short_write) {
    std::remove(tmp.c_str());
    throw InputError::Detail(path.string(), "", "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError::Detail(path.string(), "", "cannot move the finished file into place");
  }
}

namespace {

// Reads an existing results.jsonl for --resume: rows by id (the first line of an id wins). A
// last line without its newline is what a killed run leaves: it is cut off the file, so the
// candidate is recomputed and appended cleanly.
std::map<std::string, BatchRow> ReadResults(const std::filesystem::path& path) {
  std::map<std::string, BatchRow> out;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::Detail(path.string(), "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  in.close();
  const std::string text = ss.str();
  std::size_t pos = 0;
  for (std::size_t line_no = 1; pos < text.size(); ++line_no) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      std::filesystem::resize_file(path, pos);
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    const std::string where = fmt::format("{}:line {}", path.string(), line_no);
    pos = nl + 1;
    if (TrimmedView(line).empty()) continue;
    BatchRow row = BatchRowFromJson(ParseJsonText(line, where), where);
    out.emplace(row.id, std::move(row));
  }
  return out;
}

}  // namespace

BatchOutcome RunBatch(const RouteSet& set, const std::filesystem::path& base_dir,
                      const CandidateEvaluator& evaluate, const BatchOptions& options) {
  const std::filesystem::path& dir = options.out_dir;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError::Detail(dir.string(), "", "cannot create the output directory");
  const std::filesystem::path results = dir / "results.jsonl";
  const bool exists = std::filesystem::exists(results);
  if (exists && !options.resume)
    throw InputError::Detail(results.string(), "",
                             "already exists: pass --resume to continue it, or choose another "
                             "--out");
  std::map<std::string, BatchRow> done;
  if (exists) done = ReadResults(results);

  BatchOutcome outcome;
  std::vector<const BatchCandidate*> todo;
  for (const BatchCandidate& c : set.candidates) {
    if (!options.shard.Contains(c.index)) continue;
    if (const auto it = done.find(c.id); it != done.end()) {
      outcome.rows.push_back(it->second);
      ++outcome.resumed;
    } else {
      todo.push_back(&c);
    }
  }

  std::FILE* f = std::fopen(results.c_str(), "ab");
  if (!f) throw InputError::Detail(results.string(), "", "cannot open file for writing");
  std::vector<BatchRow> computed(todo.size());
  std::mutex write_mutex;
  bool write_failed = false;
  {
    ProgressBar bar("batch", todo.size(), options.progress);
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    const auto n = static_cast<std::ptrdiff_t>(todo.size());
    // Dynamic scheduling: candidates differ in cost (a geometry failure stops early). Which
    // thread computes a candidate does not change its result: each is independent.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      const std::size_t i = static_cast<std::size_t>(k);
      BatchRow row = EvaluateCandidate(*todo[i], base_dir, evaluate);
      std::string line;
      try {
        line = BatchRowJson(row).dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
      } catch (...) {
        line.clear();
      }
      {
        std::lock_guard<std::mutex> lock(write_mutex);
        if (line.empty() || std::fwrite(line.data(), 1, line.size(), f) != line.size() ||
            std::fflush(f) != 0)
          write_failed = true;
      }
      bar.Advance();
      computed[i] = std::move(row);
    }
  }
  const bool close_failed = std::fclose(f) != 0;
  if (write_failed || close_failed) throw InputError::Detail(results.string(), "", "write failed");

  outcome.computed = computed.size();
  for (BatchRow& r : computed) outcome.rows.push_back(std::move(r));
  SortBatchRows(outcome.rows);
  for (const BatchRow& r : outcome.rows) {
    if (!r.ok)
      ++outcome.errors;
    else if (r.verdict == "feasible")
      ++outcome.feasible;
    else if (r.verdict == "geometry")
      ++outcome.geometry;
    else
      ++outcome.infeasible;
  }
  WriteFileAtomically(dir / "summary.csv", BatchSummaryCsv(outcome.rows));
  return outcome;
}

}  // namespace acsroute
