// The tool's own values for the Cesium browser test (scripts/cesium-test.sh), computed from the
// library's data, not from a CZML file: it runs `simulate`, `run` or `reference` the way the
// command does (the same scenario loader, reference, plant and pipeline; they are deterministic)
// and writes, at chosen times, the satellite position p_EoS_E = R_IE(t)^T p_IoS_I and the body
// attitude R_EB = R_IE(t)^T R_IB as a quaternion [x, y, z, w] (converted here by Shepperd's
// method, not by Eigen or the CZML writer), the observation point, the polylines' ends and
// counts and the checks' worst points. The times: sample nodes and a time between two samples
// (the position there is the orbit's, Orbit::StateAt; the attitude between output rows is not
// known to the tool, so orientations are compared at nodes only).
//
// Usage: acsroute_czml_expected simulate|run|reference SCENARIO OUT.json

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <exception>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "acsroute/io/geojson_output.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/pipeline/pipeline.hpp"
#include "acsroute/simulation/simulation.hpp"

namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }

// Shepperd's method (S. W. Shepperd, "Quaternion from rotation matrix", J. Guidance and
// Control 1(3), 1978, 223-224) for the Hamilton quaternion whose matrix is m (v' = m v), i.e.
// m = (w^2 - |q|^2) I + 2 q q^T + 2 w [q x]; returned [x, y, z, w] with w >= 0.
std::array<double, 4> QuaternionXyzw(const Eigen::Matrix3d& m) {
  const double tr = m(0, 0) + m(1, 1) + m(2, 2);
  double x, y, z, w;
  if (tr > m(0, 0) && tr > m(1, 1) && tr > m(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    w = s / 4;
    x = (m(2, 1) - m(1, 2)) / s;
    y = (m(0, 2) - m(2, 0)) / s;
    z = (m(1, 0) - m(0, 1)) / s;
  } else if (m(0, 0) >= m(1, 1) && m(0, 0) >= m(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + m(0, 0) - m(1, 1) - m(2, 2));
    w = (m(2, 1) - m(1, 2)) / s;
    x = s / 4;
    y = (m(0, 1) + m(1, 0)) / s;
    z = (m(0, 2) + m(2, 0)) / s;
  } else if (m(1, 1) >= m(2, 2)) {
    const double s = 2.0 * std::sqrt(1.0 + m(1, 1) - m(0, 0) - m(2, 2));
    w = (m(0, 2) - m(2, 0)) / s;
    x = (m(0, 1) + m(1, 0)) / s;
    y = s / 4;
    z = (m(1, 2) + m(2, 1)) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + m(2, 2) - m(0, 0) - m(1, 1));
    w = (m(1, 0) - m(0, 1)) / s;
    x = (m(0, 2) + m(2, 0)) / s;
    y = (m(1, 2) + m(2, 1)) / s;
    z = s / 4;
  }
  const double n = std::sqrt(x * x + y * y + z * z + w * w);
  const double sign = w < 0 ? -1.0 : 1.0;
  return {sign * x / n, sign * y / n, sign * z / n, sign * w / n};
}

struct Node {
  double t;
  Eigen::Vector3d p_IoS_I;
  Eigen::Matrix3d R_IB;
  Eigen::Vector3d p_EoT_E;  // the observation point of the satellite's attitude source
};

json Polyline(const std::vector<Eigen::Vector3d>& p) {
  return {{"count", p.size()}, {"first", Vec(p.front())}, {"last", Vec(p.back())}};
}

std::vector<Eigen::Vector3d> DistinctTimes(const acsroute::GroundTrace& g) {
  std::vector<Eigen::Vector3d> p;
  for (std::size_t i = 0; i < g.t.size(); ++i)
    if (i == 0 || g.t[i] != g.t[i - 1]) p.push_back(g.p_EoT_E[i]);
  return p;
}

int Main(const std::string& command, const std::string& scenario_path, const std::string& out) {
  using namespace acsroute;
  const Scenario sc = LoadScenario(scenario_path);
  const ReferenceGenerator gen = sc.reference_generator();
  const EarthModel& earth = sc.mission.earth;
  const Orbit& orbit = sc.mission.orbit;
  std::vector<Node> nodes;
  std::vector<std::string> ids = {"satellite", "observation-point", "route"};
  std::optional<GroundTrace> reference, simulated;
  std::vector<Check> checks;
  auto add_rows = [&](const std::vector<SimulationRow>& rows) {
    for (const SimulationRow& r : rows)
      if (nodes.empty() || r.t != nodes.back().t)
        nodes.push_back(
            {r.t, orbit.StateAt(r.t).p_IoS_I, r.q_IB.toRotationMatrix(), r.p_EoT_actual_E});
    simulated = SimulatedGroundTrace(rows);
  };
  auto add_reference = [&](const ReferenceTrajectory& traj) {
    for (const ReferenceSample& s : traj.samples)
      if (nodes.empty() || s.t != nodes.back().t)
        nodes.push_back(
            {s.t, s.p_IoS_I, s.R_IR * sc.mission.spacecraft.camera.R_BC.transpose(), s.p_EoT_E});
    reference = ReferenceGroundTrace(traj);
  };
  if (command == "simulate") {
    const ReferenceTrajectory ref = SynthesizeReference(gen, sc.reference_options());
    const SimulationModel model{gen, ref, sc.mission.spacecraft, sc.mission.disturbances};
    std::vector<SimulationRow> rows;
    Simulate(model, sc.mission.control, sc.simulation,
             [&](const SimulationRow& r) { rows.push_back(r); });
    add_rows(rows);
  } else if (command == "run") {
    PipelineOptions po;
    po.keep_series = true;
    const PipelineResult r = RunPipeline(sc, po);
    if (!r.rows.empty()) {
      add_rows(r.rows);
      reference = ReferenceGroundTrace(r.reference);
    } else {
      add_reference(r.reference);
    }
    checks = r.check.checks;
  } else if (command == "reference") {
    add_reference(SynthesizeReference(gen, sc.reference_options()));
  } else {
    std::cerr << "unknown command " << command << "\n";
    return 2;
  }
  if (nodes.size() < 8) {
    std::cerr << "too few samples: " << nodes.size() << "\n";
    return 2;
  }

  json polylines;
  polylines["route"] = Polyline(RouteGroundPoints(*sc.mission.route));
  if (reference) {
    ids.push_back("reference-track");
    polylines["reference-track"] = Polyline(DistinctTimes(*reference));
  }
  if (simulated) {
    ids.push_back("simulated-track");
    polylines["simulated-track"] = Polyline(DistinctTimes(*simulated));
  }
  json worst = json::array();
  for (const Check& c : checks) {
    if (c.worst_p_EoT_E.isZero()) continue;
    ids.push_back("check-" + c.name);
    worst.push_back(
        {{"id", "check-" + c.name}, {"name", c.name}, {"p_EoT_E_m", Vec(c.worst_p_EoT_E)}});
  }

  const std::size_t n = nodes.size();
  json satellite = json::array(), points = json::array();
  for (const std::size_t i :
       {std::size_t{0}, std::size_t{1}, n / 5, n / 3, n / 2, 3 * n / 4, n - 2, n - 1}) {
    const Node& k = nodes[i];
    const Eigen::Matrix3d R_EI = earth.R_IE(k.t).transpose();
    const std::array<double, 4> q = QuaternionXyzw(R_EI * k.R_IB);
    satellite.push_back({{"t_s", k.t},
                         {"node", true},
                         {"p_EoS_E_m", Vec(R_EI * k.p_IoS_I)},
                         {"q_EB_xyzw", json::array({q[0], q[1], q[2], q[3]})}});
    points.push_back({{"t_s", k.t}, {"p_EoT_E_m", Vec(k.p_EoT_E)}});
  }
  // Between nodes: the orbit's position at the midpoint of two samples.
  for (const std::size_t i : {n / 3, n - 2}) {
    const double t = 0.5 * (nodes[i].t + nodes[i + 1].t);
    satellite.push_back({{"t_s", t},
                         {"node", false},
                         {"p_EoS_E_m", Vec(earth.R_IE(t).transpose() * orbit.StateAt(t).p_IoS_I)},
                         {"q_EB_xyzw", nullptr}});
  }

  // The epoch as the scenario file states it (not as the tool parsed it), or the documented
  // nominal epoch of an undated scenario (docs/czml.md).
  std::ifstream in(scenario_path);
  const json raw = json::parse(in);
  const bool dated = raw.contains("epoch_utc");
  const json result = {
      {"command", command},
      {"scenario", sc.name},
      {"epoch_utc", dated ? raw["epoch_utc"].get<std::string>() : "2000-01-01T12:00:00Z"},
      {"dated", dated},
      {"start_t_s", nodes.front().t},
      {"stop_t_s", nodes.back().t},
      {"samples", n},
      {"entity_ids", ids},
      {"satellite", satellite},
      {"observation_point", points},
      {"polylines", polylines},
      {"checks", worst}};
  std::ofstream f(out);
  f << result.dump(1) << "\n";
  return f ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: acsroute_czml_expected simulate|run|reference SCENARIO OUT.json\n";
    return 2;
  }
  try {
    return Main(argv[1], argv[2], argv[3]);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
