// Gain tables over a sweep of scenario variants.
#include "acsroute/batch/gain_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <exception>

#include "acsroute/io/input_error.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/pipeline/pipeline.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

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

std::size_t Sweep::cells() const {
  std::size_t n = 1;
  for (const SweepAxis& a : axes) n *= a.labels.size();
  return axes.empty() ? 1 : n;
}

Sweep LoadSweep(const std::filesystem::path& path) {
  const json doc = ReadJsonFile(path);
  const std::string file = path.string();
  if (!doc.is_object()) throw InputError(file, "", "an object", DescribeJsonValue(doc));
  for (const auto& [k, v] : doc.items())
    if (k != "base" && k != "confirm" && k != "axes" && k != "description")
      throw InputError::Detail(file, k,
                               "unknown key (expected \"base\", \"confirm\", \"axes\", "
                               "\"description\")");
  Sweep s;
  s.file = file;
  if (!doc.contains("base") || !doc["base"].is_string())
    throw InputError(file, "base", "the base scenario file name (a string)",
                     doc.contains("base") ? DescribeJsonValue(doc["base"]) : "nothing");
  const std::filesystem::path base = path.parent_path() / doc["base"].get<std::string>();
  s.base = ReadJsonFile(base);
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
    const std::string p = "axes." + name;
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
          throw InputError(file, p + "." + label, "a merge patch (an object)",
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
  return s;
}

std::vector<GainRow> RunGainTable(const Sweep& sw, int threads,
                                  const std::function<void()>& on_done) {
  const std::size_t n = sw.cells();
  std::vector<GainRow> rows(n);
  auto run_cell = [&](std::size_t c) {
    GainRow& r = rows[c];
    r.index = c;
    json doc = sw.base;
    std::size_t rem = c;
    // Last axis varies fastest.
    std::vector<std::size_t> idx(sw.axes.size());
    for (std::size_t k = sw.axes.size(); k-- > 0;) {
      idx[k] = rem % sw.axes[k].labels.size();
      rem /= sw.axes[k].labels.size();
    }
    std::string where = sw.file + " cell " + std::to_string(c);
    for (std::size_t k = 0; k < sw.axes.size(); ++k) {
      r.labels.push_back(sw.axes[k].labels[idx[k]]);
      doc.merge_patch(sw.axes[k].patches[idx[k]]);
      where += fmt::format(" {}={}", sw.axes[k].name, sw.axes[k].labels[idx[k]]);
    }
    try {
      const Scenario sc = ParseScenario(doc, where, sw.base_dir);
      PipelineOptions po;
      po.force_tune = true;
      po.confirm = sw.confirm;
      const PipelineResult p = RunPipeline(sc, po);
      r.ok = true;
      r.verdict = p.verdict;
      if (!p.tuning) {
        r.error = p.reasons.empty() ? "no gain design" : p.reasons.front();
        return;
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
    } catch (const std::exception& e) {
      r.ok = false;
      r.error = e.what();
    }
  };
#ifdef _OPENMP
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (long c = 0; c < static_cast<long>(n); ++c) {
    run_cell(static_cast<std::size_t>(c));
    if (on_done) {
#pragma omp critical(acsroute_gain_table_progress)
      on_done();
    }
  }
#else
  (void)threads;
  for (std::size_t c = 0; c < n; ++c) {
    run_cell(c);
    if (on_done) on_done();
  }
#endif
  return rows;
}

namespace {

std::string Csv(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ""; }
std::string CsvText(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
const char* kColumns[] = {"verdict",
                          "k_a_Nm",
                          "k_omega_Nms",
                          "natural_frequency_min_rad_s",
                          "natural_frequency_max_rad_s",
                          "damping_ratio_min",
                          "damping_ratio_max",
                          "predicted_max_displacement_m",
                          "predicted_max_image_velocity_error_along_m_s",
                          "predicted_max_image_velocity_error_cross_m_s",
                          "margin_displacement",
                          "margin_image_velocity_error",
                          "binding_constraint",
                          "solvers_agree",
                          "simulated_max_displacement_m",
                          "simulated_max_image_velocity_error_along_m_s",
                          "simulated_max_image_velocity_error_cross_m_s",
                          "simulated_within_bounds",
                          "error"};

std::vector<std::string> Cells(const GainRow& r) {
  return {r.ok ? r.verdict : "error",
          Csv(r.k_a),
          Csv(r.k_omega),
          Csv(r.w_n_min),
          Csv(r.w_n_max),
          Csv(r.zeta_min),
          Csv(r.zeta_max),
          Csv(r.pred_displacement),
          Csv(r.pred_dV_along),
          Csv(r.pred_dV_cross),
          Csv(r.margin_displacement),
          Csv(r.margin_dV),
          r.binding,
          r.ok && std::isfinite(r.k_a) ? (r.solvers_agree ? "true" : "false") : "",
          Csv(r.sim_displacement),
          Csv(r.sim_dV_along),
          Csv(r.sim_dV_cross),
          std::isfinite(r.sim_displacement) ? (r.sim_within_bounds ? "true" : "false") : "",
          r.error};
}

}  // namespace

std::string GainTableCsv(const Sweep& sw, const std::vector<GainRow>& rows) {
  std::string out = "cell";
  for (const SweepAxis& a : sw.axes) {
    out += ',';
    out += CsvText(a.name);
  }
  for (const char* c : kColumns) out += std::string(",") + c;
  out += "\n";
  for (const GainRow& r : rows) {
    out += std::to_string(r.index);
    for (const std::string& l : r.labels) {
      out += ',';
      out += CsvText(l);
    }
    for (const std::string& c : Cells(r)) {
      out += ',';
      out += CsvText(c);
    }
    out += "\n";
  }
  return out;
}

std::string GainTableMarkdown(const Sweep& sw, const std::vector<GainRow>& rows) {
  auto esc = [](std::string s) {
    std::string o;
    for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
    return o;
  };
  std::string out = fmt::format("# Gain table: {}\n\n{} cells{}.\n\n", esc(sw.file), rows.size(),
                                sw.confirm ? ", each confirmed by simulation" : "");
  out += "| cell |";
  for (const SweepAxis& a : sw.axes) out += fmt::format(" {} |", esc(a.name));
  out +=
      " verdict | k_a [N m] | k_ω [N m s] | ω_n [rad/s] | ζ | pred. disp. [m] | pred. dV2/dV3 "
      "[m/s] | binding | agree | sim. disp. [m] | sim. dV2/dV3 [m/s] | note |\n|";
  for (std::size_t k = 0; k < sw.axes.size() + 13; ++k) out += " --- |";
  out += "\n";
  auto g = [](double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("-"); };
  for (const GainRow& r : rows) {
    out += fmt::format("| {} |", r.index);
    for (const std::string& l : r.labels) out += fmt::format(" {} |", esc(l));
    out += fmt::format(
        " {} | {} | {} | {}-{} | {}-{} | {} | {} / {} | {} | {} | {} | {} / {} | {} |\n",
        r.ok ? r.verdict : "error", g(r.k_a), g(r.k_omega), g(r.w_n_min), g(r.w_n_max),
        g(r.zeta_min), g(r.zeta_max), g(r.pred_displacement), g(r.pred_dV_along),
        g(r.pred_dV_cross), esc(r.binding),
        r.ok && std::isfinite(r.k_a) ? (r.solvers_agree ? "yes" : "**NO**") : "-",
        g(r.sim_displacement), g(r.sim_dV_along), g(r.sim_dV_cross),
        esc(!r.error.empty() ? r.error
                             : (std::isfinite(r.sim_displacement) && !r.sim_within_bounds
                                    ? "simulated above a bound"
                                    : "")));
  }
  return out;
}

json GainTableJson(const Sweep& sw, const std::vector<GainRow>& rows) {
  json arr = json::array();
  for (const GainRow& r : rows) {
    json j;
    j["cell"] = r.index;
    json in;
    for (std::size_t k = 0; k < sw.axes.size(); ++k) in[sw.axes[k].name] = r.labels[k];
    j["inputs"] = in;
    const std::vector<std::string> c = Cells(r);
    for (std::size_t k = 0; k < c.size(); ++k) {
      const std::string key = kColumns[k];
      if (key == "verdict" || key == "binding_constraint" || key == "error") {
        j[key] = c[k];
      } else if (key == "solvers_agree" || key == "simulated_within_bounds") {
        j[key] = c[k].empty() ? json(nullptr) : json(c[k] == "true");
      } else {
        j[key] = c[k].empty() ? json(nullptr) : json(std::stod(c[k]));
      }
    }
    arr.push_back(j);
  }
  return arr;
}

}  // namespace acsroute
