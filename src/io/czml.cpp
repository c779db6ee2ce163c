#include "acsroute/io/czml.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "acsroute/io/atomic_file.hpp"
#include "acsroute/io/escape.hpp"
#include "acsroute/io/reference_io.hpp"
#include "acsroute/models/time.hpp"

namespace acsroute {
namespace {

using nlohmann::json;

// CZML rgba colours [r, g, b, a], 0..255.
json Rgba(int r, int g, int b, int a = 255) { return {{"rgba", json::array({r, g, b, a})}}; }

double Finite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(fmt::format("CZML: {} is not finite", what));
  return v;
}

void AppendPosition(json& a, const Eigen::Vector3d& p_E, const char* what) {
  for (int i = 0; i < 3; ++i) a.push_back(Finite(p_E[i], what));
}

// Indices of the samples written: strictly increasing times (CZML samples are keyed by time; a
// repeated time would replace the previous sample in Cesium).
template <class TimeOf>
std::vector<std::size_t> IncreasingTimes(std::size_t n, TimeOf time_of, const char* what) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = Finite(time_of(i), what);
    if (!kept.empty()) {
      const double prev = time_of(kept.back());
      if (t < prev) throw std::invalid_argument(fmt::format("CZML: {} out of time order", what));
      if (t == prev) continue;
    }
    kept.push_back(i);
  }
  return kept;
}

std::string Interval(const Scenario& sc, double t0, double t1) {
  return CzmlTime(sc, t0) + "/" + CzmlTime(sc, t1);
}

std::string Number(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "n/a"; }

json GroundPolyline(const std::string& id, const std::string& name, const std::string& description,
                    const std::vector<Eigen::Vector3d>& p_E, const json& color, double width) {
  json cartesian = json::array();
  for (const Eigen::Vector3d& p : p_E) AppendPosition(cartesian, p, "a ground point");
  return {{"id", id},
          {"name", name},
          {"description", description},
          {"polyline",
           {{"positions", {{"cartesian", std::move(cartesian)}}},
            {"clampToGround", true},
            {"width", width},
            {"material", {{"solidColor", {{"color", color}}}}}}}};
}

json TrackPolyline(const Scenario& sc, const std::string& id, const std::string& what,
                   const GroundTrace& trace, const json& color) {
  const std::vector<std::size_t> kept = IncreasingTimes(
      trace.t.size(), [&](std::size_t i) { return trace.t[i]; }, "a track time");
  std::vector<Eigen::Vector3d> points;
  for (const std::size_t i : kept) points.push_back(trace.p_EoT_E[i]);
  const std::string description = fmt::format(
      "{}: {} points, t = {} s to {} s ({} to {}); positions p_EoT_E in the "
      "Earth-fixed frame E [m], on the scenario's ellipsoid.",
      EscapeHtml(what), points.size(), Number(trace.t[kept.front()]), Number(trace.t[kept.back()]),
      CzmlTime(sc, trace.t[kept.front()]), CzmlTime(sc, trace.t[kept.back()]));
  return GroundPolyline(id, what, description, points, color, 2.0);
}

}  // namespace

EarthFixedSatelliteState EarthFixedState(const EarthModel& earth, double t,
                                         const Eigen::Vector3d& p_IoS_I,
                                         const Eigen::Quaterniond& q_IB) {
  const Eigen::Matrix3d R_EI = earth.R_IE(t).transpose();
  const Eigen::Quaterniond q_EI(R_EI);
  return {t, R_EI * p_IoS_I, (q_EI * q_IB).normalized()};
}

std::vector<EarthFixedSatelliteState> ReferenceSatelliteStates(const ReferenceTrajectory& traj,
                                                               const EarthModel& earth,
                                                               const Camera& camera) {
  const std::vector<BodyAttitudeState> attitude = ReferenceBodyAttitude(traj, camera);
  std::vector<EarthFixedSatelliteState> states;
  states.reserve(attitude.size());
  for (std::size_t i = 0; i < attitude.size(); ++i)
    states.push_back(
        EarthFixedState(earth, attitude[i].t, traj.samples[i].p_IoS_I, attitude[i].q_IB));
  return states;
}

std::vector<EarthFixedSatelliteState> SimulatedSatelliteStates(
    const std::vector<BodyAttitudeState>& attitude, const EarthModel& earth, const Orbit& orbit) {
  std::vector<EarthFixedSatelliteState> states;
  states.reserve(attitude.size());
  for (const BodyAttitudeState& a : attitude)
    states.push_back(EarthFixedState(earth, a.t, orbit.StateAt(a.t).p_IoS_I, a.q_IB));
  return states;
}

std::string CzmlEpoch(const Scenario& sc) {
  // Nanoseconds: an epoch_utc given finer than microseconds is kept (7.5 km/s * 0.5 us = 4 mm).
  return sc.mission.epoch ? FormatUtc(sc.mission.epoch->utc, 9) : std::string(kCzmlUndatedEpoch);
}

std::string CzmlTime(const Scenario& sc, double t) {
  Finite(t, "a time");
  const UtcInstant epoch = sc.mission.epoch ? sc.mission.epoch->utc : ParseUtc(kCzmlUndatedEpoch);
  return FormatUtc(AddSeconds(epoch, t), 6);
}

json CzmlDocument(const Scenario& sc, const CzmlContent& content) {
  const bool dated = sc.mission.epoch.has_value();
  const std::string epoch = CzmlEpoch(sc);
  const bool simulated = content.attitude_source == CzmlAttitudeSource::kSimulation;
  const Route& route = *sc.mission.route;

  // The time span shown: the satellite's samples, else the tracks', else the epoch.
  double t0 = 0.0, t1 = 0.0;
  bool have_span = false;
  auto widen = [&](double a, double b) {
    t0 = have_span ? std::min(t0, a) : a;
    t1 = have_span ? std::max(t1, b) : b;
    have_span = true;
  };
  if (!content.satellite.empty()) widen(content.satellite.front().t, content.satellite.back().t);
  for (const std::optional<GroundTrace>* g : {&content.reference, &content.simulated})
    if (*g && !(*g)->t.empty()) widen((*g)->t.front(), (*g)->t.back());

  const std::string frame_text =
      dated ? "Positions are Cartesian metres in the Earth-fixed frame E, the ITRS (CZML FIXED; "
              "Cesium's FIXED frame is the ITRF that realises it). Times are seconds from the "
              "scenario's epoch_utc " +
                  epoch + " (UTC; seconds are SI seconds, leap seconds counted)."
            : "Positions are Cartesian metres in the model's rotating Earth-fixed frame E (CZML "
              "FIXED: x to longitude 0, z to the north pole). The scenario is undated: its t = 0 "
              "is written at the nominal epoch " +
                  epoch +
                  ", which is no real date (only the clock display and the Sun lighting depend on "
                  "it).";
  const std::string ellipsoid_text = fmt::format(
      " Ground points lie on the scenario's ellipsoid (a = {} m, 1/f = {}); Cesium "
      "draws the globe as WGS-84, so only the cartographic display differs where they "
      "are not the same.",
      Number(sc.mission.earth.ellipsoid.a), Number(1.0 / sc.mission.earth.ellipsoid.flattening));
  const std::string attitude_text =
      "The satellite's orientation is the unit quaternion [x, y, z, w] of R_EB = R_EI R_IB: it "
      "takes body-frame (B) components to Earth-fixed components, as Cesium's entity "
      "orientation does. " +
      std::string(simulated ? "It is the closed-loop simulation's plant attitude under law (7)."
                            : "It is the body attitude the reference motion asks for (camera "
                              "frame C on the reference frame R, R_IB = R_IR R_BC^T).");

  json doc = {
      {"id", "document"},
      {"name", fmt::format("acsroute {}: {}{}", simulated ? "simulation" : "reference motion",
                           sc.name, dated ? "" : " (undated: nominal epoch " + epoch + ")")},
      {"version", "1.0"},
      {"description", frame_text + ellipsoid_text + " " + attitude_text}};
  if (have_span) {
    doc["clock"] = {{"interval", Interval(sc, t0, t1)},
                    {"currentTime", CzmlTime(sc, t0)},
                    {"multiplier", 1},
                    {"range", "LOOP_STOP"},
                    {"step", "SYSTEM_CLOCK_MULTIPLIER"}};
  }
  json packets = json::array({std::move(doc)});

  if (!content.satellite.empty()) {
    const std::vector<EarthFixedSatelliteState>& s = content.satellite;
    const std::vector<std::size_t> kept = IncreasingTimes(
        s.size(), [&](std::size_t i) { return s[i].t; }, "a satellite time");
    json cartesian = json::array(), quaternion = json::array();
    for (const std::size_t i : kept) {
      cartesian.push_back(s[i].t);
      AppendPosition(cartesian, s[i].p_EoS_E, "a satellite position");
      quaternion.push_back(s[i].t);
      // Eigen's storage meets the file order in QuaternionQ123C: [x, y, z, w], w >= 0, which
      // is CZML's unitQuaternion order.
      for (const double c : QuaternionQ123C(s[i].q_EB))
        quaternion.push_back(Finite(c, "a satellite quaternion"));
    }
    const double ts0 = s[kept.front()].t, ts1 = s[kept.back()].t;
    packets.push_back(
        {{"id", "satellite"},
         {"name", sc.name + " satellite"},
         {"description", fmt::format("{} {} samples, t = {} s to {} s.", EscapeHtml(attitude_text),
                                     kept.size(), Number(ts0), Number(ts1))},
         {"availability", Interval(sc, ts0, ts1)},
         {"position",
          {{"epoch", epoch},
           {"referenceFrame", "FIXED"},
           {"interpolationAlgorithm", "LAGRANGE"},
           {"interpolationDegree", 5},
           {"cartesian", std::move(cartesian)}}},
         {"orientation",
          {{"epoch", epoch},
           {"interpolationAlgorithm", "LINEAR"},
           {"interpolationDegree", 1},
           {"unitQuaternion", std::move(quaternion)}}},
         {"point",
          {{"pixelSize", 8},
           {"color", Rgba(255, 255, 255)},
           {"outlineColor", Rgba(0, 0, 0)},
           {"outlineWidth", 1}}},
         {"label",
          {{"text", sc.name},
           {"font", "12pt sans-serif"},
           {"horizontalOrigin", "LEFT"},
           {"pixelOffset", {{"cartesian2", json::array({10, 0})}}},
           {"fillColor", Rgba(255, 255, 255)}}},
         {"path",
          {{"show", true},
           {"width", 1},
           {"leadTime", 0},
           {"trailTime", ts1 - ts0},
           {"resolution", 1},
           {"material", {{"solidColor", {{"color", Rgba(255, 255, 255, 160)}}}}}}}});
  }

  // The observation point that goes with the satellite's attitude, moving with the clock.
  const std::optional<GroundTrace>& moving = simulated ? content.simulated : content.reference;
  if (moving && !moving->t.empty()) {
    const std::vector<std::size_t> kept = IncreasingTimes(
        moving->t.size(), [&](std::size_t i) { return moving->t[i]; }, "a track time");
    json cartesian = json::array();
    for (const std::size_t i : kept) {
      cartesian.push_back(moving->t[i]);
      AppendPosition(cartesian, moving->p_EoT_E[i], "an observation point");
    }
    packets.push_back(
        {{"id", "observation-point"},
         {"name", simulated ? "simulated observation point" : "reference observation point"},
         {"description", simulated ? "The boresight's ground point of the simulated attitude "
                                     "(SimulationRow::p_EoT_actual_E), in E [m]."
                                   : "The reference's observation point on the route "
                                     "(ReferenceSample::p_EoT_E), in E [m]."},
         {"availability", Interval(sc, moving->t[kept.front()], moving->t[kept.back()])},
         {"position",
          {{"epoch", epoch},
           {"referenceFrame", "FIXED"},
           {"interpolationAlgorithm", "LINEAR"},
           {"interpolationDegree", 1},
           {"cartesian", std::move(cartesian)}}},
         {"point",
          {{"pixelSize", 7},
           {"color", simulated ? Rgba(255, 80, 80) : Rgba(80, 160, 255)},
           {"disableDepthTestDistance", 1e30}}}});
  }

  const std::vector<Eigen::Vector3d> route_points = RouteGroundPoints(route);
  packets.push_back(GroundPolyline(
      "route", "route",
      fmt::format("The route, {} points evenly spaced in the route parameter over [{}, {}], "
                  "length {} m; positions p_EoT_E in E [m] on the scenario's ellipsoid.",
                  route_points.size(), Number(route.p_begin()), Number(route.p_end()),
                  Number(route.Length(route.p_begin(), route.p_end()))),
      route_points, Rgba(255, 215, 0), 4.0));
  if (content.reference && !content.reference->t.empty())
    packets.push_back(TrackPolyline(sc, "reference-track", "reference observation point track",
                                    *content.reference, Rgba(80, 160, 255)));
  if (content.simulated && !content.simulated->t.empty())
    packets.push_back(TrackPolyline(sc, "simulated-track", "simulated observation point track",
                                    *content.simulated, Rgba(255, 80, 80)));

  if (content.checks) {
    for (const Check& c : *content.checks) {
      if (c.worst_p_EoT_E.isZero()) continue;  // no point was evaluated for this check
      json position = json::array();
      AppendPosition(position, c.worst_p_EoT_E, "a check's worst point");
      const std::string margin = c.margin ? Number(*c.margin) : std::string("n/a");
      const std::string description = fmt::format(
          "<table><tr><th>check</th><td>{}</td></tr><tr><th>value</th><td>{} {}</td></tr>"
          "<tr><th>limit</th><td>{} {}</td></tr><tr><th>margin</th><td>{}</td></tr>"
          "<tr><th>passed</th><td>{}</td></tr><tr><th>hard</th><td>{}</td></tr>"
          "<tr><th>t</th><td>{} s ({})</td></tr></table>",
          EscapeHtml(c.name), Number(c.value), EscapeHtml(c.unit), Number(c.limit),
          EscapeHtml(c.unit), margin, c.passed ? "yes" : "NO", c.hard ? "yes" : "no (estimate)",
          Number(c.worst_t), CzmlTime(sc, c.worst_t));
      const json color = c.passed ? Rgba(60, 200, 60) : Rgba(230, 40, 40);
      packets.push_back(
          {{"id", "check-" + c.name},
           {"name", "worst point of check " + c.name},
           {"description", description},
           {"position", {{"referenceFrame", "FIXED"}, {"cartesian", std::move(position)}}},
           {"point",
            {{"pixelSize", 9},
             {"color", color},
             {"outlineColor", Rgba(0, 0, 0)},
             {"outlineWidth", 1},
             {"disableDepthTestDistance", 1e30}}},
           {"label",
            {{"text", fmt::format("{}: margin {}", c.name, margin)},
             {"font", "11pt sans-serif"},
             {"horizontalOrigin", "LEFT"},
             {"pixelOffset", {{"cartesian2", json::array({8, -8})}}},
             {"fillColor", color},
             {"disableDepthTestDistance", 1e30}}}});
    }
  }
  return packets;
}

void WriteCzml(const std::filesystem::path& path, const Scenario& sc, const CzmlContent& content) {
  const json doc = CzmlDocument(sc, content);
  std::string text = "[\n";
  for (std::size_t i = 0; i < doc.size(); ++i) {
    text += doc[i].dump();
    text += i + 1 < doc.size() ? ",\n" : "\n";
  }
  text += "]\n";
  WriteFileAtomic(path, text);
}

}  // namespace acsroute
