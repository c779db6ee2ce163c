// Gain tables over a sweep of scenario variants.
#include "acsroute/batch/gain_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <utility>
#include <variant>

#include "acsroute/batch/sweep.hpp"
#include "acsroute/io/csv.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_number.hpp"
#include "acsroute/io/json_reader.hpp"
#include "acsroute/io/provenance.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/math/work_limits.hpp"
#include "acsroute/pipeline/pipeline.hpp"
#include "acsroute/report/report.hpp"

namespace acsroute {
namespace {

using nlohmann::json;

// Shorthand axes: the merge patch for one value.
std::optional<json> ShorthandPatch(const std::string& name, double v) {
  if (name == "max_displacement_m") return json{{"targets", {{"max_displacement_m", v}}}};
  if (name == "max_image_velocity_error_m_s")
    return json{{"targets", {{"max_image_velocity_error_m_s", v}, {"blur", nullptr}}}};
  if (name == "safety_factor") return json{{"tuning", {{"safety_factor", v}}}};
  if (name == "altitude_m") return json{{"orbit", {{"altitude_m", v}, {"radius_m", nullptr}}}};
  if (name == "max_torque_Nm") return json{{"satellite", {{"wheels", {{"max_torque_Nm", v}}}}}};
  if (name == "control_rate_Hz") return json{{"control", {{"rate_Hz", v}}}};
  return std::nullopt;
}

std::string Label(double v) { return fmt::format("{:g}", v); }

double Nan() { return std::numeric_limits<double>::quiet_NaN(); }

}  // namespace

double Sweep::CellCount() const {
  double n = 1;
  for (const SweepAxis& a : axes) n *= static_cast<double>(a.labels.size());
  return n;
}

std::size_t Sweep::cells() const { return static_cast<std::size_t>(CellCount()); }

Sweep LoadSweep(const std::filesystem::path& path) {
  const std::string text = ReadTextFile(path);
  const json doc = ParseJsonText(text, path.string());
  const std::string file = path.string();
  if (!doc.is_object()) throw InputError(file, "", "an object", DescribeJsonValue(doc));
  for (const auto& [k, v] : doc.items())
    if (k != "base" && k != "confirm" && k != "axes" && k != "description" && k != "limits")
      throw InputError::Detail(file, CutForMessage(k),
                               "unknown key (expected \"base\", \"confirm\", \"axes\", "
                               "\"description\", \"limits\")");
  Sweep s;
  s.file = file;
  s.sha256 = Sha256Hex(text);
  if (!doc.contains("base") || !doc["base"].is_string())
    throw InputError(file, "base", "the base scenario file name (a string)",
                     doc.contains("base") ? DescribeJsonValue(doc["base"]) : "nothing");
  const std::filesystem::path base = path.parent_path() / doc["base"].get<std::string>();
  const std::string base_text = ReadTextFile(base);
  s.base = ParseJsonText(base_text, base.string());
  s.base_file = base.string();
  s.base_sha256 = Sha256Hex(base_text);
  s.base_dir = base.parent_path();
  if (doc.contains("confirm")) {
    if (!doc["confirm"].is_boolean())
      throw InputError(file, "confirm", "a boolean", DescribeJsonValue(doc["confirm"]));
    s.confirm = doc["confirm"].get<bool>();
  }
  if (!doc.contains("axes") || !doc["axes"].is_object() || doc["axes"].empty())
    throw InputError(file, "axes", "a non-empty object of sweep axes",
                     doc.contains("axes") ? DescribeJsonValue(doc["axes"]) : "nothing");
  for (const auto& [name, v] : doc["axes"].items()) {
    const std::string p = "axes." + CutForMessage(name);
    SweepAxis a;
    a.name = name;
    if (v.is_array()) {
      if (v.empty()) throw InputError(file, p, "at least one value", "an empty array");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string pi = fmt::format("{}[{}]", p, i);
        if (!v[i].is_number()) throw InputError(file, pi, "a number", DescribeJsonValue(v[i]));
        const double x = v[i].get<double>();
        const auto patch = ShorthandPatch(name, x);
        if (!patch)
          throw InputError::Detail(
              file, p,
              "an array of values needs a shorthand axis name (max_displacement_m, "
              "max_image_velocity_error_m_s, safety_factor, altitude_m, max_torque_Nm, "
              "control_rate_Hz); other axes map labels to merge patches: {\"label\": {...}}");
        a.labels.push_back(Label(x));
        a.patches.push_back(*patch);
      }
    } else if (v.is_object()) {
      if (v.empty()) throw InputError(file, p, "at least one labelled patch", "an empty object");
      for (const auto& [label, patch] : v.items()) {
        if (!patch.is_object())
          throw InputError(file, p + "." + CutForMessage(label), "a merge patch (an object)",
                           DescribeJsonValue(patch));
        a.labels.push_back(label);
        a.patches.push_back(patch);
      }
    } else {
      throw InputError(file, p, "an array of numbers or an object of labelled patches",
                       DescribeJsonValue(v));
    }
    s.axes.push_back(std::move(a));
  }
  if (doc.contains("limits")) {
    const Section limits(doc["limits"], "limits", file);
    limits.AllowOnly({"max_cells"});
    s.max_cells = limits.Number("max_cells", WorkLimits::kCapRange, s.max_cells);
  }
  // Before anything is allocated per cell: a product of many axes overflows any integer.
  std::string sizes;
  for (std::size_t k = 0; k < s.axes.size(); ++k)
    sizes += k == 8  ? " x ..."
             : k > 8 ? ""
                     : fmt::format("{}{}", k ? " x " : "", s.axes[k].labels.size());
  try {
    CheckWork("the sweep", s.CellCount(), "cells", fmt::format("{} axes: {}", s.axes.size(), sizes),
              s.max_cells, "limits.max_cells", "split the sweep or raise the limit");
  } catch (const WorkLimitError& e) {
    throw InputError::Detail(file, "axes", e.what());
  }
  return s;
}

namespace {

// The labels of cell c, one per axis (the last axis varies fastest).
std::vector<std::size_t> CellChoice(const Sweep& sw, std::size_t c) {
  std::vector<std::size_t> idx(sw.axes.size());
  for (std::size_t k = sw.axes.size(); k-- > 0;) {
    idx[k] = c % sw.axes[k].labels.size();
    c /= sw.axes[k].labels.size();
  }
  return idx;
}

GainRow CellRow(const Sweep& sw, std::size_t c) {
  GainRow r;
  r.index = c;
  const std::vector<std::size_t> idx = CellChoice(sw, c);
  for (std::size_t k = 0; k < sw.axes.size(); ++k) r.labels.push_back(sw.axes[k].labels[idx[k]]);
  return r;
}

// The base with the cell's patches applied in axis order, named "FILE cell C AXIS=LABEL ...".
SweepCase CellCase(const Sweep& sw, std::size_t c) {
  SweepCase sc;
  sc.scenario = sw.base;
  sc.location = fmt::format("{} cell {}", sw.file, c);
  const std::vector<std::size_t> idx = CellChoice(sw, c);
  for (std::size_t k = 0; k < sw.axes.size(); ++k) {
    MergeScenarioPatch(sc.scenario, sw.axes[k].patches[idx[k]]);
    sc.location += fmt::format(" {}={}", sw.axes[k].name, sw.axes[k].labels[idx[k]]);
  }
  return sc;
}

// The pipeline with gain design forced on one cell's scenario.
GainRow EvaluateCell(const Sweep& sw, std::size_t c, const Scenario& sc) {
  GainRow r = CellRow(sw, c);
  PipelineOptions po;
  po.force_tune = true;
  po.confirm = sw.confirm;
  const PipelineResult p = RunPipeline(sc, po);
  r.ok = true;
  r.verdict = VerdictName(p.verdict);
  if (!p.tuning) {
    r.error = p.reasons.empty() ? "no gain design" : p.reasons.front();
    return r;
  }
  const TuningResult& t = *p.tuning;
  r.k_a = t.k_a;
  r.k_omega = t.k_omega;
  const Prediction& pr = t.predicted;
  r.w_n_min = std::min({pr.axes[0].w_n, pr.axes[1].w_n, pr.axes[2].w_n});
  r.w_n_max = pr.bandwidth;
  r.zeta_min = pr.zeta_min;
  r.zeta_max = pr.zeta_max;
  r.pred_displacement = pr.max_displacement;
  r.pred_dV_along = pr.max_dV_along;
  r.pred_dV_cross = pr.max_dV_cross;
  r.margin_displacement = pr.max_displacement > 0
                              ? sc.mission.targets.max_displacement / pr.max_displacement - 1
                              : Nan();
  const double dv = std::max(pr.max_dV_along, pr.max_dV_cross);
  r.margin_dV = dv > 0 ? sc.mission.targets.max_image_velocity_error / dv - 1 : Nan();
  r.binding = t.binding.empty() ? "" : t.binding.front();
  r.solvers_agree = t.solvers_agree;
  if (p.simulation) {
    r.sim_displacement = p.simulation->max_displacement;
    r.sim_dV_along = p.simulation->max_dV_along;
    r.sim_dV_cross = p.simulation->max_dV_cross;
    r.sim_within_bounds = true;
    for (const ConfirmationRow& cr : p.confirmation) r.sim_within_bounds &= !cr.exceeded;
  }
  return r;
}

// The doubles, texts and flags of a row: the one list the worker processes' encoding
// (EncodeGainRow, DecodeGainRow) writes and reads.
constexpr double GainRow::*kRowNumbers[] = {&GainRow::k_a,
                                            &GainRow::k_omega,
                                            &GainRow::w_n_min,
                                            &GainRow::w_n_max,
                                            &GainRow::zeta_min,
                                            &GainRow::zeta_max,
                                            &GainRow::pred_displacement,
                                            &GainRow::pred_dV_along,
                                            &GainRow::pred_dV_cross,
                                            &GainRow::margin_displacement,
                                            &GainRow::margin_dV,
                                            &GainRow::sim_displacement,
                                            &GainRow::sim_dV_along,
                                            &GainRow::sim_dV_cross};
constexpr std::string GainRow::*kRowTexts[] = {&GainRow::error, &GainRow::verdict,
                                               &GainRow::binding};
constexpr bool GainRow::*kRowFlags[] = {&GainRow::ok, &GainRow::solvers_agree,
                                        &GainRow::sim_within_bounds};

// CBOR keeps every double exactly (NaN and infinities too) and every byte of the texts.
std::string EncodeGainRow(const GainRow& r) {
  json j;
  j["index"] = r.index;
  j["labels"] = r.labels;
  for (const auto member : kRowNumbers) j["numbers"].push_back(r.*member);
  for (const auto member : kRowTexts) j["texts"].push_back(r.*member);
  for (const auto member : kRowFlags) j["flags"].push_back(r.*member);
  const std::vector<std::uint8_t> bytes = json::to_cbor(j);
  return std::string(bytes.begin(), bytes.end());
}

GainRow DecodeGainRow(const std::string& bytes) {
  const json j = json::from_cbor(bytes);
  GainRow r;
  r.index = j.at("index").get<std::size_t>();
  r.labels = j.at("labels").get<std::vector<std::string>>();
  std::size_t k = 0;
  for (const auto member : kRowNumbers) r.*member = j.at("numbers").at(k++).get<double>();
  k = 0;
  for (const auto member : kRowTexts) r.*member = j.at("texts").at(k++).get<std::string>();
  k = 0;
  for (const auto member : kRowFlags) r.*member = j.at("flags").at(k++).get<bool>();
  return r;
}

}  // namespace

std::vector<GainRow> RunGainTable(const Sweep& sw, int threads,
                                  const std::function<void()>& on_done, bool processes) {
  std::vector<GainRow> rows;
  rows.reserve(sw.cells());
  SweepTask<GainRow> task;
  task.count = sw.cells();
  task.base_dir = sw.base_dir;
  task.threads = threads;
  task.processes = processes;
  task.encode = EncodeGainRow;
  task.decode = DecodeGainRow;
  task.make_case = [&](std::size_t c) { return CellCase(sw, c); };
  task.evaluate = [&](std::size_t c, const Scenario& sc) { return EvaluateCell(sw, c, sc); };
  task.error_row = [&](std::size_t c, const std::string& message) {
    GainRow r = CellRow(sw, c);
    r.error = message;
    return r;
  };
  if (on_done) task.on_finished = [&](std::size_t, const GainRow&) { on_done(); };
  task.deliver = [&](std::size_t, GainRow&& r) { rows.push_back(std::move(r)); };
  RunSweep(task);
  return rows;
}

namespace {

// A value of the table: text, a number (NaN: not applicable) or a flag (none: not applicable).
using Value = std::variant<std::string, double, std::optional<bool>>;

// The columns after the axis labels, key and value, in CSV order: the one list the CSV header,
// the CSV rows and the JSON objects are made from.
std::vector<std::pair<const char*, Value>> Columns(const GainRow& r) {
  const std::optional<bool> agree =
      r.ok && std::isfinite(r.k_a) ? std::optional<bool>(r.solvers_agree) : std::nullopt;
  const std::optional<bool> within =
      std::isfinite(r.sim_displacement) ? std::optional<bool>(r.sim_within_bounds) : std::nullopt;
  return {{"verdict", r.ok ? r.verdict : std::string("error")},
          {"k_a_Nm", r.k_a},
          {"k_omega_Nms", r.k_omega},
          {"natural_frequency_min_rad_s", r.w_n_min},
          {"natural_frequency_max_rad_s", r.w_n_max},
          {"damping_ratio_min", r.zeta_min},
          {"damping_ratio_max", r.zeta_max},
          {"predicted_max_displacement_m", r.pred_displacement},
          {"predicted_max_image_velocity_error_along_m_s", r.pred_dV_along},
          {"predicted_max_image_velocity_error_cross_m_s", r.pred_dV_cross},
          {"margin_displacement", r.margin_displacement},
          {"margin_image_velocity_error", r.margin_dV},
          {"binding_constraint", r.binding},
          {"solvers_agree", agree},
          {"simulated_max_displacement_m", r.sim_displacement},
          {"simulated_max_image_velocity_error_along_m_s", r.sim_dV_along},
          {"simulated_max_image_velocity_error_cross_m_s", r.sim_dV_cross},
          {"simulated_within_bounds", within},
          {"error", r.error}};
}

std::string CsvValue(const Value& v) {
  if (const auto* text = std::get_if<std::string>(&v)) return *text;
  if (const auto* number = std::get_if<double>(&v)) return CsvNumber(*number);
  return CsvBool(std::get<std::optional<bool>>(v));
}

json JsonValue(const Value& v) {
  if (const auto* text = std::get_if<std::string>(&v)) return *text;
  if (const auto* number = std::get_if<double>(&v)) return detail::JsonNumber(*number);
  const std::optional<bool>& flag = std::get<std::optional<bool>>(v);
  return flag ? json(*flag) : json();
}

}  // namespace

std::string GainTableCsv(const Sweep& sw, const std::vector<GainRow>& rows) {
  std::vector<std::string> header = {"cell"};
  for (const SweepAxis& a : sw.axes) header.push_back(a.name);
  for (const auto& [key, value] : Columns(GainRow{})) header.emplace_back(key);
  std::string out = CsvRow(header);
  for (const GainRow& r : rows) {
    std::vector<std::string> fields = {CsvInteger(static_cast<std::int64_t>(r.index))};
    fields.insert(fields.end(), r.labels.begin(), r.labels.end());
    for (const auto& [key, value] : Columns(r)) fields.push_back(CsvValue(value));
    out += CsvRow(fields);
  }
  return out;
}

namespace {

// The sweep axes the table groups by: the targets (one section per combination), then the
// disturbance level (rows ordered by it within a section).
bool IsTargetAxis(const std::string& name) {
  // The shorthand axes whose patch sets the "targets" section (ShorthandPatch, one list).
  const std::optional<json> patch = ShorthandPatch(name, 1.0);
  return patch && patch->contains("targets");
}
constexpr const char* kDisturbanceAxis = "safety_factor";

// A readable column heading of an axis: the shorthand axes by meaning and unit, generic axes
// (merge patches) by their own name.
std::string AxisHeading(const std::string& name) {
  if (name == "max_displacement_m") return "pointing target [m]";
  if (name == "max_image_velocity_error_m_s") return "blur target [m/s]";
  if (name == kDisturbanceAxis) return "disturbance safety factor";
  if (name == "altitude_m") return "altitude [m]";
  if (name == "max_torque_Nm") return "wheel max torque [N m]";
  if (name == "control_rate_Hz") return "control rate [Hz]";
  return name;
}

// The margin of a predicted bound against its target (target / predicted - 1) as a report
// reads it. At the optimum of a binding target the margin is zero up to the solvers' stopping
// tolerance, so |margin| <= kBindingMarginTolerance is "at target" (not a failure): the same
// tolerance that marks a constraint active (analysis/tuning.cpp Binding: 1e-6).
constexpr double kBindingMarginTolerance = 1e-6;
std::string MarginCell(double margin) {
  if (!std::isfinite(margin)) return "-";
  if (std::abs(margin) <= kBindingMarginTolerance) return "at target";
  return FormatMargin(margin);
}

}  // namespace

ReportDocument GainTableDocument(const Sweep& sw, const std::vector<GainRow>& rows) {
  ReportDocument d;
  d.title = "Gain table: " + sw.file;
  d.provenance = ProvenanceLine(
      {{"sweep", sw.file, sw.sha256}, {"base scenario", sw.base_file, sw.base_sha256}});
  std::vector<std::size_t> target_axes, other_axes;
  std::optional<std::size_t> disturbance_axis;
  for (std::size_t k = 0; k < sw.axes.size(); ++k) {
    if (IsTargetAxis(sw.axes[k].name))
      target_axes.push_back(k);
    else if (sw.axes[k].name == kDisturbanceAxis)
      disturbance_axis = k;
    else
      other_axes.push_back(k);
  }
  d.verdict =
      fmt::format("{} cells{}; {} ran, {} with an error, {} with disagreeing solvers.", rows.size(),
                  sw.confirm ? ", each confirmed by simulation" : "",
                  std::count_if(rows.begin(), rows.end(), [](const GainRow& r) { return r.ok; }),
                  std::count_if(rows.begin(), rows.end(), [](const GainRow& r) { return !r.ok; }),
                  std::count_if(rows.begin(), rows.end(), [](const GainRow& r) {
                    return r.ok && std::isfinite(r.k_a) && !r.solvers_agree;
                  }));

  // Sections: one per combination of the target axes' labels, in the order of first
  // appearance (cell order); rows within by disturbance level (the axis's own order), then cell.
  std::vector<std::string> group_keys;
  std::map<std::string, std::vector<const GainRow*>> groups;
  for (const GainRow& r : rows) {
    std::string key;
    for (std::size_t k : target_axes)
      key += (key.empty() ? "" : ", ") + AxisHeading(sw.axes[k].name) + " " + r.labels[k];
    if (!groups.count(key)) group_keys.push_back(key);
    groups[key].push_back(&r);
  }
  const auto level = [&](const GainRow* r) -> std::size_t {
    if (!disturbance_axis) return 0;
    const auto& labels = sw.axes[*disturbance_axis].labels;
    return static_cast<std::size_t>(
        std::find(labels.begin(), labels.end(), r->labels[*disturbance_axis]) - labels.begin());
  };
  auto g = [](double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-"); };
  auto range = [&](double lo, double hi) {
    return std::isfinite(lo) || std::isfinite(hi) ? g(lo) + "-" + g(hi) : std::string("-");
  };
  std::size_t n_group = 0;
  for (const std::string& key : group_keys) {
    std::vector<const GainRow*>& members = groups[key];
    std::stable_sort(members.begin(), members.end(),
                     [&](const GainRow* a, const GainRow* b) { return level(a) < level(b); });
    ReportSection s{fmt::format("targets-{}", ++n_group),
                    target_axes.empty() ? std::string("Cells (the base scenario's targets)")
                                        : "Targets: " + key,
                    {}};
    ReportTable t;
    t.header = {"cell"};
    if (disturbance_axis) t.header.push_back(AxisHeading(kDisturbanceAxis));
    for (std::size_t k : other_axes) t.header.push_back(AxisHeading(sw.axes[k].name));
    for (const char* h :
         {"verdict", "k_a [N m]", "k_ω [N m s]", "ω_n [rad/s]", "ζ", "predicted displacement [m]",
          "displacement margin", "predicted dV along / across [m/s]", "blur margin", "binding",
          "solvers agree", "simulated displacement [m]", "simulated dV along / across [m/s]",
          "note"})
      t.header.emplace_back(h);
    for (const GainRow* rp : members) {
      const GainRow& r = *rp;
      std::vector<std::string> row = {std::to_string(r.index)};
      if (disturbance_axis) row.push_back(r.labels[*disturbance_axis]);
      for (std::size_t k : other_axes) row.push_back(r.labels[k]);
      const bool have_gains = r.ok && std::isfinite(r.k_a);
      const std::string note = !r.error.empty() ? r.error
                               : std::isfinite(r.sim_displacement) && !r.sim_within_bounds
                                   ? "simulated above a bound"
                                   : "";
      for (std::string cell :
           {r.ok ? r.verdict : std::string("error"), g(r.k_a), g(r.k_omega),
            range(r.w_n_min, r.w_n_max), range(r.zeta_min, r.zeta_max), g(r.pred_displacement),
            MarginCell(r.margin_displacement), g(r.pred_dV_along) + " / " + g(r.pred_dV_cross),
            MarginCell(r.margin_dV), r.binding.empty() ? std::string("-") : r.binding,
            std::string(have_gains ? (r.solvers_agree ? "yes" : "NO") : "-"), g(r.sim_displacement),
            g(r.sim_dV_along) + " / " + g(r.sim_dV_cross), note})
        row.push_back(std::move(cell));
      t.rows.push_back(std::move(row));
      t.row_status.push_back(!r.ok || (have_gains && !r.solvers_agree) ? ReportStatus::kFail
                                                                       : ReportStatus::kNone);
    }
    s.blocks.push_back(std::move(t));
    d.sections.push_back(std::move(s));
  }
  ReportSection how{"reading", "How to read the table", {}};
  how.blocks.push_back(ReportParagraph{
      "One section per combination of the pointing and blur targets, rows by disturbance "
      "safety factor. Margins are target / predicted bound - 1 (negative misses the target); "
      "\"at target\" is a binding target met to the solvers' tolerance (|margin| <= 1e-6). "
      "The CSV and JSON tables hold every number at full precision (docs/gains.md).",
      ReportStatus::kNone});
  d.sections.push_back(std::move(how));
  return d;
}

std::string GainTableMarkdown(const Sweep& sw, const std::vector<GainRow>& rows) {
  // No plots: nothing is written beside the text.
  return RenderMarkdown(GainTableDocument(sw, rows), {}, "");
}

json GainTableJson(const Sweep& sw, const std::vector<GainRow>& rows) {
  json arr = json::array();
  for (const GainRow& r : rows) {
    json j;
    j["cell"] = r.index;
    json in;
    for (std::size_t k = 0; k < sw.axes.size(); ++k) in[sw.axes[k].name] = r.labels[k];
    j["inputs"] = in;
    for (const auto& [key, value] : Columns(r)) j[key] = JsonValue(value);
    arr.push_back(j);
  }
  return arr;
}

}  // namespace acsroute
