#include "acsroute/io/scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

#include "acsroute/analysis/tuning.hpp"
#include "acsroute/guidance/guidance.hpp"
#include "acsroute/io/geojson.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_reader.hpp"
#include "acsroute/io/provenance.hpp"
#include "acsroute/math/angles.hpp"
#include "acsroute/math/work_limits.hpp"
#include "acsroute/models/controller.hpp"
#include "acsroute/models/kepler_j2.hpp"
#include "acsroute/models/sgp4.hpp"
#include "acsroute/models/time.hpp"
#include "acsroute/models/tle.hpp"
#include "acsroute/pipeline/pipeline.hpp"
#include "acsroute/simulation/simulation.hpp"

namespace acsroute {

using nlohmann::json;

namespace {

// A number as the messages print it (shortest round-trip form).
std::string Num(double v) { return fmt::format("{}", v); }

// ---------------------------------------------------------------------------------------------
// Sections.

// Section "earth". A dated scenario (`epoch` given) takes the WGS-84 ellipsoid by default, its
// rotation from the epoch (the keys that would set it are refused) and its Earth orientation
// parameters from here; `eop` receives them.
EarthModel ParseEarth(const std::optional<Section>& s, bool dated,
                      EarthOrientationParameters* eop) {
  EarthModel earth;
  earth.ellipsoid = dated ? Ellipsoid::Wgs84() : Ellipsoid::Krasovsky1940();
  if (!s) return earth;
  const std::vector<std::string> eop_keys = {"ut1_minus_utc_s", "polar_motion_x_arcsec",
                                             "polar_motion_y_arcsec"};
  const std::vector<std::string> rotation_keys = {"rotation_rate_rad_s", "greenwich_angle_deg"};
  std::vector<std::string> common = {"model", "mu_m3_s2"};
  common.insert(common.end(), rotation_keys.begin(), rotation_keys.end());
  common.insert(common.end(), eop_keys.begin(), eop_keys.end());
  std::vector<std::string> custom = common;
  custom.insert(custom.end(), {"semi_major_axis_m", "inverse_flattening", "flattening"});
  s->AllowOnly(custom);
  for (const std::string& k : dated ? rotation_keys : eop_keys) {
    if (!s->Has(k)) continue;
    throw s->Detail(k, dated ? "the Earth's rotation of a dated scenario comes from "
                               "\"epoch_utc\" (ERFA's Earth rotation angle): remove the key"
                             : "applies only to a dated scenario (give \"epoch_utc\")");
  }
  if (dated) {
    eop->ut1_minus_utc = s->Number("ut1_minus_utc_s", EarthOrientationParameters::kUt1MinusUtcRange,
                                   eop->ut1_minus_utc);
    constexpr double kRadPerArcsec = kRadPerDeg / 3600.0;
    eop->xp = kRadPerArcsec * s->Number("polar_motion_x_arcsec",
                                        EarthOrientationParameters::kPolarMotionArcsecRange, 0.0);
    eop->yp = kRadPerArcsec * s->Number("polar_motion_y_arcsec",
                                        EarthOrientationParameters::kPolarMotionArcsecRange, 0.0);
  }

  const std::string model = s->Choice("model", {"krasovsky1940", "wgs84", "custom"},
                                      std::string(dated ? "wgs84" : "krasovsky1940"));
  if (model == "custom") {
    earth.ellipsoid.a = s->Number("semi_major_axis_m", Ellipsoid::kSemiMajorAxisRange);
    const std::string which = s->ExactlyOne("inverse_flattening", "flattening");
    earth.ellipsoid.flattening = which == "flattening"
                                     ? s->Number("flattening", Range::ClosedOpen(0, 1))
                                     : 1.0 / s->Number("inverse_flattening", Range::Above(1));
  } else {
    s->AllowOnlyFor(common, fmt::format("\"model\": \"{}\" (only to \"custom\")", model));
    earth.ellipsoid = model == "wgs84" ? Ellipsoid::Wgs84() : Ellipsoid::Krasovsky1940();
  }
  earth.mu = s->Number("mu_m3_s2", Range::Above(0), 3.986004418e14);
  earth.rotation_rate = s->Number("rotation_rate_rad_s", Range::AtLeast(0), 7.292115e-5);
  earth.greenwich_angle_t0 = s->Degrees("greenwich_angle_deg", Range::Closed(-360, 360), 0.0);
  return earth;
}

// Mean anomaly [rad] from the true anomaly nu [rad] on an ellipse of eccentricity e < 1.
double MeanFromTrueAnomaly(double nu, double e) {
  const double E = 2.0 * std::atan2(std::sqrt(1.0 - e) * std::sin(nu / 2),
                                    std::sqrt(1.0 + e) * std::cos(nu / 2));
  return E - e * std::sin(E);
}

// A number of an OMM, which Space-Track writes as a JSON string ("15.49") and CelesTrak as a
// JSON number.
double OmmNumber(const Section& s, const std::string& key, const Range& range) {
  if (!s.Has(key) || !s.Get(key).is_string()) return s.Number(key, range);
  const std::string text = s.Get(key).get<std::string>();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw s.Error(key, "a number (or a string holding one)", DescribeJsonValue(s.Get(key)));
  if (!range.Contains(v)) throw s.Error(key, range.Describe(), text);
  return v;
}

// An SGP4 orbit from a TLE ("line1", "line2") or an OMM object ("omm"), for a dated scenario.
Orbit ParseSgp4Orbit(const Section& s, const EarthModel& earth, const Epoch& epoch) {
  MeanElements el;
  if (s.Has("omm")) {
    if (s.Has("line1") || s.Has("line2"))
      throw s.Detail("omm", "give either \"line1\" and \"line2\" or \"omm\", not both");
    const Section o = s.Child("omm");
    o.AllowOnly({"OBJECT_NAME",
                 "OBJECT_ID",
                 "NORAD_CAT_ID",
                 "EPOCH",
                 "MEAN_MOTION",
                 "ECCENTRICITY",
                 "INCLINATION",
                 "RA_OF_ASC_NODE",
                 "ARG_OF_PERICENTER",
                 "MEAN_ANOMALY",
                 "BSTAR",
                 "MEAN_MOTION_DOT",
                 "MEAN_MOTION_DDOT",
                 "CCSDS_OMM_VERS",
                 "COMMENT",
                 "CREATION_DATE",
                 "ORIGINATOR",
                 "CENTER_NAME",
                 "REF_FRAME",
                 "TIME_SYSTEM",
                 "MEAN_ELEMENT_THEORY",
                 "EPHEMERIS_TYPE",
                 "CLASSIFICATION_TYPE",
                 "ELEMENT_SET_NO",
                 "REV_AT_EPOCH"});
    auto require = [&](const char* key, const char* value) {
      if (o.Has(key) && o.String(key) != value)
        throw o.Error(key, fmt::format("\"{}\" (SGP4 mean elements)", value),
                      "\"" + o.String(key) + "\"");
    };
    require("REF_FRAME", "TEME");
    require("TIME_SYSTEM", "UTC");
    require("MEAN_ELEMENT_THEORY", "SGP4");
    el.name = o.String("OBJECT_NAME", "");
    if (o.Has("NORAD_CAT_ID"))
      el.catalog_number =
          static_cast<int>(OmmNumber(o, "NORAD_CAT_ID", Range::Closed(0, 999999999)));
    std::string when = o.String("EPOCH");
    if (!when.empty() && when.back() != 'Z') when += "Z";  // OMM epochs are UTC without a zone
    UtcInstant u;
    try {
      u = ParseUtc(when);
    } catch (const std::invalid_argument& e) {
      throw o.Detail("EPOCH", e.what());
    }
    el.epoch_jd = u.jd1;
    el.epoch_jd_fraction = u.jd2;
    constexpr double kRevPerDay = 2.0 * kPi / 1440.0;  // [rad/min] per rev/day
    el.mean_motion = kRevPerDay * OmmNumber(o, "MEAN_MOTION", Range::Above(0));
    el.eccentricity = OmmNumber(o, "ECCENTRICITY", Range::ClosedOpen(0, 1));
    el.inclination = kRadPerDeg * OmmNumber(o, "INCLINATION", Range::Closed(0, 180));
    el.raan = kRadPerDeg * OmmNumber(o, "RA_OF_ASC_NODE", Range::Closed(-360, 360));
    el.arg_perigee = kRadPerDeg * OmmNumber(o, "ARG_OF_PERICENTER", Range::Closed(-360, 360));
    el.mean_anomaly = kRadPerDeg * OmmNumber(o, "MEAN_ANOMALY", Range::Closed(-360, 360));
    el.bstar = o.Has("BSTAR") ? OmmNumber(o, "BSTAR", Range::Closed(-1, 1)) : 0.0;
    el.mean_motion_dot =
        o.Has("MEAN_MOTION_DOT") ? OmmNumber(o, "MEAN_MOTION_DOT", Range::Any()) : 0.0;
    el.mean_motion_ddot =
        o.Has("MEAN_MOTION_DDOT") ? OmmNumber(o, "MEAN_MOTION_DDOT", Range::Any()) : 0.0;
  } else {
    const std::string l1 = s.String("line1"), l2 = s.String("line2");
    try {
      el = ParseTle(l1, l2, s.String("name", ""));
    } catch (const TleError& e) {
      const std::string field = e.field();
      throw s.Detail(field.rfind("line 2", 0) == 0 ? "line2" : "line1", e.what());
    }
  }
  std::shared_ptr<const Sgp4> model;
  try {
    model = std::make_shared<const Sgp4>(el);
  } catch (const std::exception& e) {
    throw s.Detail(s.Has("omm") ? "omm" : "line2", e.what());
  }
  // SGP4's time: minutes of UTC Julian date since the element epoch (the element sets'
  // convention, leap seconds not counted), here in seconds.
  const double tsince0 =
      ((epoch.utc.jd1 - el.epoch_jd) + (epoch.utc.jd2 - el.epoch_jd_fraction)) * 86400.0;
  const TimeScales t0 = ScalesAt(epoch, 0.0);
  Orbit orbit = Orbit::FromSgp4(model, tsince0, t0.ut11, t0.ut12, earth);
  // SGP4 errors (decay, eccentricity out of range) would otherwise appear mid-run.
  try {
    (void)orbit.StateAt(0.0);
  } catch (const std::exception& e) {
    throw s.Detail(s.Has("omm") ? "omm" : "line2",
                   fmt::format("SGP4 cannot propagate the element set to epoch_utc ({:.2f} days "
                               "after its epoch): {}",
                               tsince0 / 86400.0, e.what()));
  }
  return orbit;
}

Orbit ParseOrbit(const Section& s, const EarthModel& earth, const std::optional<Epoch>& epoch) {
  const std::vector<std::string> circular = {
      "type", "radius_m", "altitude_m", "inclination_deg", "raan_deg", "arg_latitude_deg", "frame"};
  const std::vector<std::string> keplerian = {
      "type",     "semi_major_axis_m", "eccentricity",     "inclination_deg",
      "raan_deg", "arg_perigee_deg",   "mean_anomaly_deg", "true_anomaly_deg",
      "frame"};
  const std::vector<std::string> kepler_j2 = {"type",
                                              "semi_major_axis_m",
                                              "altitude_m",
                                              "eccentricity",
                                              "inclination_deg",
                                              "sun_synchronous",
                                              "raan_deg",
                                              "ltan_h",
                                              "arg_perigee_deg",
                                              "mean_anomaly_deg",
                                              "true_anomaly_deg",
                                              "j2",
                                              "frame"};
  const std::vector<std::string> tle = {"type", "name", "line1", "line2", "omm"};
  std::vector<std::string> all;
  for (const auto* list : {&circular, &keplerian, &kepler_j2, &tle})
    for (const auto& k : *list)
      if (std::find(all.begin(), all.end(), k) == all.end()) all.push_back(k);
  s.AllowOnly(all);

  const std::string type = s.Choice("type", {"circular", "keplerian", "kepler_j2", "tle"});
  const auto& allowed = type == "circular"    ? circular
                        : type == "keplerian" ? keplerian
                        : type == "kepler_j2" ? kepler_j2
                                              : tle;
  s.AllowOnlyFor(allowed, fmt::format("\"type\": \"{}\"", type));
  if (type == "tle") {
    if (!epoch)
      throw s.Detail("type",
                     "a TLE needs a dated scenario: give \"epoch_utc\" (the time origin "
                     "the element set is propagated to)");
    return ParseSgp4Orbit(s, earth, *epoch);
  }
  // The elements' frame: a dated scenario's elements refer to the true equator and the CIO of
  // its epoch (the CIRS, the frame of the Earth's J2 and of the local time of the node) unless
  // "frame": "gcrs" says the GCRS; undated ones to I.
  Eigen::Matrix3d R_I_F = Eigen::Matrix3d::Identity();
  if (s.Has("frame") && !epoch)
    throw s.Detail("frame", "applies only to a dated scenario (give \"epoch_utc\")");
  if (epoch && s.Choice("frame", {"cirs", "gcrs"}, std::string("cirs")) == "cirs")
    R_I_F = EarthOrientationAt(*epoch, 0.0).R_I_CIRS;
  const double a_eq = earth.ellipsoid.a;
  const Range angle = Range::Closed(-360, 360);

  if (type == "kepler_j2") {
    KeplerJ2::Parameters par;
    par.mu = earth.mu;
    par.equatorial_radius = a_eq;
    par.j2 = s.Number("j2", Range::Closed(0, 0.1), par.j2);
    KeplerElements el;
    const std::string size_key = s.ExactlyOne("semi_major_axis_m", "altitude_m");
    el.semi_major_axis = size_key == "semi_major_axis_m"
                             ? s.Number("semi_major_axis_m", Range::Above(0))
                             : a_eq + s.Number("altitude_m", Range::Any());
    el.eccentricity = s.Number("eccentricity", Range::ClosedOpen(0, 1), 0.0);
    if (el.semi_major_axis * (1 - el.eccentricity) < a_eq)
      throw s.Detail(size_key,
                     fmt::format("orbit below the surface: perigee radius {:.3f} km < "
                                 "equatorial radius a = {:.3f} km",
                                 el.semi_major_axis * (1 - el.eccentricity) / 1e3, a_eq / 1e3));
    const bool sso = s.Bool("sun_synchronous", false);
    if (sso) {
      if (s.Has("inclination_deg"))
        throw s.Detail("inclination_deg",
                       "follows from \"sun_synchronous\": true (remove one of the two)");
      try {
        el.inclination = SunSynchronousInclination(el.semi_major_axis, el.eccentricity, par);
      } catch (const std::invalid_argument& e) {
        throw s.Detail(size_key, e.what());
      }
    } else {
      el.inclination = s.Degrees("inclination_deg", Range::Closed(0, 180));
    }
    s.AtMostOne("raan_deg", "ltan_h");
    if (s.Has("ltan_h")) {
      if (!epoch)
        throw s.Detail("ltan_h",
                       "the local time of the node needs a dated scenario (give "
                       "\"epoch_utc\")");
      const double ltan = s.Number("ltan_h", Range::ClosedOpen(0, 24));
      // In the CIRS the Greenwich meridian is at ERA, and the mean Sun's Greenwich hour angle
      // is UT1 - 12 h (mean solar time is UT1): its right ascension there is ERA - (UT1 - 12 h).
      const TimeScales t0 = ScalesAt(*epoch, 0.0);
      const double ut1_day_fraction = std::fmod((t0.ut11 - 0.5) + t0.ut12, 1.0);
      const double mean_sun_ra =
          EarthOrientationAt(*epoch, 0.0).era - 2.0 * kPi * (ut1_day_fraction - 0.5);
      el.raan = RaanForLocalTimeOfAscendingNode(ltan, mean_sun_ra);
    } else {
      el.raan = s.Degrees("raan_deg", angle, 0.0);
    }
    el.arg_perigee = s.Degrees("arg_perigee_deg", angle, 0.0);
    s.AtMostOne("mean_anomaly_deg", "true_anomaly_deg");
    el.mean_anomaly =
        s.Has("true_anomaly_deg")
            ? MeanFromTrueAnomaly(s.Degrees("true_anomaly_deg", angle), el.eccentricity)
            : s.Degrees("mean_anomaly_deg", angle, 0.0);
    return Orbit::MeanJ2(std::make_shared<const KeplerJ2>(el, par), R_I_F);
  }

  const double inclination = s.Degrees("inclination_deg", Range::Closed(0, 180));
  const double raan = s.Degrees("raan_deg", angle, 0.0);

  // An orbit reaching below the ellipsoid's equator is reported at the key that sets it.
  auto check_perigee = [&](double r_p, std::string_view key) {
    if (r_p >= a_eq) return;
    throw s.Detail(key, fmt::format("orbit below the surface: perigee altitude {:.3f} km "
                                    "(perigee radius {:.3f} km < equatorial radius a = {:.3f} km)",
                                    (r_p - a_eq) / 1e3, r_p / 1e3, a_eq / 1e3));
  };

  if (type == "circular") {
    const std::string size_key = s.ExactlyOne("radius_m", "altitude_m");
    const double radius = size_key == "radius_m" ? s.Number("radius_m", Range::Above(0))
                                                 : a_eq + s.Number("altitude_m", Range::Any());
    const double u0 = s.Degrees("arg_latitude_deg", angle, 0.0);
    check_perigee(radius, size_key);
    return Orbit::Circular(earth.mu, radius, inclination, raan, u0, R_I_F);
  }
  KeplerElements el;
  el.semi_major_axis = s.Number("semi_major_axis_m", Range::Above(0));
  el.eccentricity = s.Number("eccentricity", Range::ClosedOpen(0, 1));
  el.inclination = inclination;
  el.raan = raan;
  el.arg_perigee = s.Degrees("arg_perigee_deg", angle, 0.0);
  const std::string anomaly = s.ExactlyOne("mean_anomaly_deg", "true_anomaly_deg");
  const double value = s.Degrees(anomaly, angle);
  el.mean_anomaly =
      anomaly == "mean_anomaly_deg" ? value : MeanFromTrueAnomaly(value, el.eccentricity);
  check_perigee(el.semi_major_axis * (1.0 - el.eccentricity), "");
  return Orbit::Keplerian(earth.mu, el, R_I_F);
}

// A 3x3 inertia matrix (rows) with entries in Spacecraft::kInertiaEntryRange, symmetric to a
// relative 1e-9 of its largest entry, returned exactly symmetrised.
Eigen::Matrix3d ReadSymmetric3(const Section& s, const std::string& key) {
  const Eigen::Matrix3d M = ReadMatrix3(s.Get(key), s.file(), s.PathOf(key));
  // Entries in range before any arithmetic on them: 1e308 would overflow the eigenvalues.
  const Range& entry = Spacecraft::kInertiaEntryRange;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!entry.Contains(M(i, j)))
        throw InputError(
            s.file(), JsonPathIndex(JsonPathIndex(s.PathOf(key), i), j),
            entry.Describe() + " kg m^2 (ten times the ISS's largest principal moment)",
            Num(M(i, j)));
  const double scale = M.cwiseAbs().maxCoeff();
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      if (std::abs(M(i, j) - M(j, i)) > 1e-9 * scale)
        throw s.Error(
            key, "a symmetric matrix (to a relative 1e-9)",
            fmt::format("[{}][{}] = {} but [{}][{}] = {}", i, j, Num(M(i, j)), j, i, Num(M(j, i))));
    }
  }
  return 0.5 * (M + M.transpose());
}

Eigen::Matrix3d ParseInertia(const Section& s) {
  const std::string key = "inertia_kg_m2";
  const Eigen::Matrix3d Js = ReadSymmetric3(s, key);
  // Ascending eigenvalues: the principal moments J_1 <= J_2 <= J_3.
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Js).eigenvalues();
  const std::string moments =
      fmt::format("principal moments {:.6g}, {:.6g}, {:.6g} kg m^2", m(0), m(1), m(2));
  if (!(m(0) > 0.0)) throw s.Error(key, "a positive definite matrix", moments);
  // The largest moment is the only one that can break J_ii <= J_jj + J_kk. Relative slack of
  // 1e-9 so that a thin plate (J_3 = J_1 + J_2 exactly) passes despite rounding.
  if (m(2) > (m(0) + m(1)) + 1e-9 * m(2))
    throw s.Error(
        key, "principal moments satisfying the triangle inequality J_ii <= J_jj + J_kk",
        fmt::format("J_3 = {:.6g} > J_1 + J_2 = {:.6g} ({})", m(2), m(0) + m(1), moments));
  return Js;
}

Camera ParseCamera(const Section& s) {
  s.AllowOnly({"focal_length_m", "image_velocity_m_s", "R_BC", "q_BC_wxyz"});
  Camera cam;
  cam.focal_length = s.Number("focal_length_m", Range::Above(0));
  cam.image_velocity = s.Number("image_velocity_m_s", Range::Above(0));
  s.AtMostOne("R_BC", "q_BC_wxyz");
  if (s.Has("R_BC")) {
    const Eigen::Matrix3d R = ReadMatrix3(s.Get("R_BC"), s.file(), s.PathOf("R_BC"));
    const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (err > 1e-9)
      throw s.Error("R_BC", "an orthonormal matrix (|R^T R - I| <= 1e-9)",
                    fmt::format("max |R^T R - I| = {:.3g}", err));
    const double det = R.determinant();
    if (std::abs(det - 1.0) > 1e-9)
      throw s.Error("R_BC", "a rotation (determinant +1)",
                    fmt::format("determinant {:.6g} (a reflection)", det));
    cam.R_BC = R;
  } else if (s.Has("q_BC_wxyz")) {
    const auto q = ReadNumbers(s.Get("q_BC_wxyz"), s.file(), s.PathOf("q_BC_wxyz"), 4,
                               "a unit quaternion [w, x, y, z]");
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) > 1e-6)
      throw s.Error("q_BC_wxyz", "a unit quaternion [w, x, y, z] (norm within 1e-6 of 1)",
                    fmt::format("norm {:.9g}", norm));
    // The one place where the JSON order w,x,y,z meets Eigen's constructor (w, x, y, z).
    cam.R_BC = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  }
  return cam;
}

Wheels ParseWheels(const Section& s) {
  s.AllowOnly({"max_torque_Nm", "min_torque_Nm", "max_momentum_Nms"});
  Wheels w;
  w.max_torque = s.Number("max_torque_Nm", Range::Above(0));
  w.min_torque = s.Number("min_torque_Nm", Range::ClosedOpen(0, w.max_torque), 0.0);
  w.max_momentum = s.Number("max_momentum_Nms", Range::Above(0));
  return w;
}

// The wheels' limits come back through `wheels`: the assembly (layout) is built from them and
// the "simulation" section's layout keys (ParseSimulation).
Spacecraft ParseSatellite(const Section& s, Wheels* wheels) {
  s.AllowOnly({"inertia_kg_m2", "camera", "wheels", "initial_total_momentum_Nms"});
  Spacecraft sc;
  sc.J_B = ParseInertia(s);
  sc.camera = ParseCamera(s.Child("camera"));
  *wheels = ParseWheels(s.Child("wheels"));
  if (s.Has("initial_total_momentum_Nms")) {
    const std::string key = "initial_total_momentum_Nms";
    const auto h = ReadNumbers(s.Get(key), s.file(), s.PathOf(key), 3, "a vector [x, y, z] in I");
    sc.initial_total_momentum_I = Eigen::Vector3d(h[0], h[1], h[2]);
  }
  return sc;
}

// [latitude, longitude] in degrees -> radians.
LatLon ReadLatLon(const json& v, const std::string& file, const std::string& path) {
  const auto ll = ReadNumbers(v, file, path, 2, "a point [latitude_deg, longitude_deg]");
  if (!Range::Closed(-90, 90).Contains(ll[0])) {
    std::string found = Num(ll[0]);
    if (std::abs(ll[1]) <= 90) found += " (points are [latitude, longitude], latitude first)";
    throw InputError(file, JsonPathIndex(path, 0), "a latitude in [-90, 90]", found);
  }
  if (!Range::Closed(-180, 180).Contains(ll[1]))
    throw InputError(file, JsonPathIndex(path, 1), "a longitude in [-180, 180]", Num(ll[1]));
  return {ll[0] * kRadPerDeg, ll[1] * kRadPerDeg};
}

std::shared_ptr<const Route> ParseRoute(const Section& s, const Ellipsoid& ell,
                                        const std::filesystem::path& base_dir) {
  // "start": "auto" (every type): the imaging start is chosen by the tool (ParseScenario).
  const std::vector<std::string> paper = {
      "type", "alpha_rad", "k", "l", "start_latitude_deg", "end_latitude_deg", "start"};
  const std::vector<std::string> waypoints = {"type", "points_deg", "start"};
  const std::vector<std::string> geojson = {"type", "file", "start"};
  const std::vector<std::string> geodesic = {"type", "from_deg", "to_deg", "start"};
  std::vector<std::string> all = paper;
  all.insert(all.end(), {"points_deg", "file", "from_deg", "to_deg"});
  s.AllowOnly(all);
  if (s.Has("start")) s.Choice("start", {"auto"});
  const std::string type = s.Choice("type", {"paper", "waypoints", "geojson", "geodesic"});
  const std::string context = fmt::format("\"type\": \"{}\"", type);

  if (type == "paper") {
    s.AllowOnlyFor(paper, context);
    const double alpha = s.Number("alpha_rad", Range::Any());
    const double k = s.Number("k", Range::Above(0));
    const double l = s.Number("l", Range::Any());
    const Range lat = Range::Open(-90, 90);
    const double start_deg = s.Number("start_latitude_deg", lat);
    const double end_deg = s.Number("end_latitude_deg", lat, -89.0);
    if (!(end_deg < start_deg))
      throw s.Error("end_latitude_deg",
                    fmt::format("a latitude below start_latitude_deg = {} (the paper's route "
                                "runs from north to south)",
                                Num(start_deg)),
                    Num(end_deg));
    try {
      return std::make_shared<PaperRoute>(
          ell, alpha, k, l, PaperRoute::ParameterAtLatitude(k, start_deg * kRadPerDeg),
          PaperRoute::ParameterAtLatitude(k, end_deg * kRadPerDeg));
    } catch (const std::invalid_argument& e) {
      throw s.Detail("", e.what());
    }
  }

  if (type == "waypoints") {
    s.AllowOnlyFor(waypoints, context);
    const json& pts = s.Get("points_deg");
    const std::string path = s.PathOf("points_deg");
    const std::string expected = fmt::format(
        "at least {} waypoints [[latitude_deg, longitude_deg], ...]", kMinSplineWaypoints);
    if (!pts.is_array()) throw InputError(s.file(), path, expected, DescribeJsonValue(pts));
    if (pts.size() < std::size_t(kMinSplineWaypoints))
      throw InputError(s.file(), path, fmt::format("at least {} waypoints", kMinSplineWaypoints),
                       fmt::format("{}", pts.size()));
    std::vector<LatLon> w;
    for (std::size_t i = 0; i < pts.size(); ++i)
      w.push_back(ReadLatLon(pts[i], s.file(), JsonPathIndex(path, i)));
    try {
      return std::make_shared<SplineRoute>(ell, std::move(w));
    } catch (const std::invalid_argument& e) {
      throw s.Detail("points_deg", e.what());
    }
  }

  if (type == "geojson") {
    s.AllowOnlyFor(geojson, context);
    const std::string given = s.String("file");
    if (given.empty()) throw s.Error("file", "a path to a GeoJSON file", "an empty string");
    std::filesystem::path route_path(given);
    if (route_path.is_relative()) route_path = (base_dir / route_path).lexically_normal();
    std::vector<LatLon> w;
    try {
      w = ReadGeoJsonLineString(route_path);
    } catch (const InputError& e) {
      throw s.Detail("file", e.what());
    }
    if (w.size() < std::size_t(kMinSplineWaypoints))
      throw s.Error("file",
                    fmt::format("a LineString of at least {} positions", kMinSplineWaypoints),
                    fmt::format("{} in {}", w.size(), route_path.string()));
    try {
      return std::make_shared<SplineRoute>(ell, std::move(w));
    } catch (const std::invalid_argument& e) {
      throw s.Detail("file", fmt::format("{}: {}", route_path.string(), e.what()));
    }
  }

  s.AllowOnlyFor(geodesic, context);
  const LatLon from = ReadLatLon(s.Get("from_deg"), s.file(), s.PathOf("from_deg"));
  const LatLon to = ReadLatLon(s.Get("to_deg"), s.file(), s.PathOf("to_deg"));
  try {
    return std::make_shared<GeodesicRoute>(ell, from, to);
  } catch (const std::invalid_argument& e) {
    throw s.Detail("", e.what());
  }
}

// Section "imaging". The start is "start_s" (seconds from the epoch) or, in a dated scenario,
// "start_utc" (an ISO 8601 UTC time at or after the epoch, or "auto").
Imaging ParseImaging(const std::optional<Section>& s, const std::optional<Epoch>& epoch) {
  Imaging im;
  if (!s) return im;
  s->AllowOnly({"start_s", "start_utc", "duration_s", "sample_interval_s", "step_s"});
  s->AtMostOne("start_s", "start_utc");
  im.start = s->Number("start_s", ReferenceOptions::kStartRange, 0.0);
  if (s->Has("start_utc")) {
    if (!epoch)
      throw s->Detail("start_utc", "applies only to a dated scenario (give \"epoch_utc\")");
    const std::string text = s->String("start_utc");
    if (text == "auto") {
      im.auto_start = true;
    } else {
      UtcInstant u;
      try {
        u = ParseUtc(text);
      } catch (const std::invalid_argument& e) {
        throw s->Detail("start_utc", e.what());
      }
      im.start = SecondsBetween(epoch->utc, u);
      if (!ReferenceOptions::kStartRange.Contains(im.start))
        throw s->Error("start_utc",
                       fmt::format("a time at or after epoch_utc {}", FormatUtc(epoch->utc)),
                       fmt::format("{} ({:.3f} s before it)", text, -im.start));
    }
  }
  im.duration = s->OptionalNumber("duration_s", ReferenceOptions::kDurationRange).value_or(NAN);
  im.sample_interval = s->Number("sample_interval_s", ReferenceOptions::kSampleIntervalRange, 0.1);
  // Default step: 0.1 s, but never coarser than the sampling.
  im.step = std::min(0.1, im.sample_interval);
  if (s->Has("step_s")) {
    im.step = s->Number("step_s", ReferenceOptions::kStepRange);
    if (im.step > im.sample_interval)
      throw s->Error(
          "step_s",
          fmt::format("a number > 0 and <= sample_interval_s = {}", Num(im.sample_interval)),
          Num(im.step));
  }
  return im;
}

Limits ParseLimits(const std::optional<Section>& s, bool dated) {
  Limits lim;
  if (!s) return lim;
  s->AllowOnly({"max_off_nadir_deg", "min_sin_zeta", "min_sun_elevation_deg",
                "max_reference_samples", "max_reference_steps", "max_simulation_steps"});
  if (s->Has("min_sun_elevation_deg")) {
    if (!dated)
      throw s->Detail("min_sun_elevation_deg",
                      "applies only to a dated scenario (give \"epoch_utc\": the Sun's place "
                      "needs a date)");
    lim.min_sun_elevation = s->Degrees("min_sun_elevation_deg", Range::Closed(-90, 90));
  }
  lim.max_off_nadir = s->Degrees("max_off_nadir_deg", ReferenceOptions::kMaxOffNadirDegRange, 45.0);
  lim.min_sin_zeta =
      s->Number("min_sin_zeta", ReferenceOptions::kMinSinZetaRange, std::sqrt(3.0) / 2.0);
  WorkLimits& w = lim.work;
  w.max_reference_samples =
      s->Number("max_reference_samples", WorkLimits::kCapRange, w.max_reference_samples);
  w.max_reference_steps =
      s->Number("max_reference_steps", WorkLimits::kCapRange, w.max_reference_steps);
  w.max_simulation_steps =
      s->Number("max_simulation_steps", WorkLimits::kCapRange, w.max_simulation_steps);
  return lim;
}

// The work the scenario asks for, against its caps, before anything is computed: the reference
// over the imaging span and the closed-loop simulation over it (docs/limits.md). Reported at
// the key that most likely asks for too much: the sampling or step when it is finer than its
// default, else the span.
void CheckScenarioWork(const Scenario& sc, const std::optional<Section>& imaging,
                       const std::optional<Section>& simulation, const std::string& file) {
  const ReferenceOptions ro = sc.reference_options();
  const double period = sc.mission.orbit.period();
  const Imaging defaults;
  auto at = [&](const std::optional<Section>& s, std::string_view finer_key, bool finer,
                const std::string& message) {
    const std::string_view key = finer ? finer_key : std::string_view("duration_s");
    if (s && s->Has(key)) return s->Detail(key, message);
    if (imaging && imaging->Has("duration_s")) return imaging->Detail("duration_s", message);
    return InputError::Detail(file, s ? s->path() : "imaging", message);
  };
  const ReferenceOptions::Size size = ro.EstimateSize(period);
  try {
    ro.CheckSize(period);
  } catch (const WorkLimitError& e) {
    if (size.samples > ro.work.max_reference_samples)
      throw at(imaging, "sample_interval_s", ro.sample_interval < defaults.sample_interval,
               e.what());
    throw at(imaging, "step_s", ro.step < defaults.step, e.what());
  }
  try {
    sc.simulation.CheckSteps(size.span, sc.mission.control);
  } catch (const WorkLimitError& e) {
    throw at(simulation, "step_s", sc.simulation.step < SimulationOptions{}.step, e.what());
  }
}

DisturbanceModel ParseDisturbances(const std::optional<Section>& s, const Eigen::Matrix3d& J_B) {
  DisturbanceModel d;
  if (!s) return d;
  s->AllowOnly({"gravity_gradient", "aerodynamic", "inertia_error_kg_m2"});
  d.gravity_gradient = s->Bool("gravity_gradient", true);
  if (const auto a = s->OptionalChild("aerodynamic")) {
    a->AllowOnly({"enabled", "drag_coefficient", "area_m2", "cp_offset_m", "cp_direction_B",
                  "density_model", "density_kg_m3"});
    AerodynamicModel& m = d.aerodynamic;
    m.enabled = a->Bool("enabled", true);
    m.drag_coefficient = a->Number("drag_coefficient", Range::Closed(0, 10), m.drag_coefficient);
    m.area = a->Number("area_m2", Range::Closed(0, 1e4), m.area);
    m.cp_offset = a->Number("cp_offset_m", Range::Closed(0, 100), m.cp_offset);
    if (a->Has("cp_direction_B")) {
      const std::string key = "cp_direction_B";
      const auto e = ReadNumbers(a->Get(key), a->file(), a->PathOf(key), 3, "a vector [x, y, z]");
      const Eigen::Vector3d v(e[0], e[1], e[2]);
      if (!(v.norm() > 0)) throw a->Error(key, "a non-zero direction", "[0, 0, 0]");
      m.cp_direction_B = v.normalized();
    }
    const std::string model =
        a->Choice("density_model", {"exponential", "fixed"}, std::string("exponential"));
    if (model == "fixed") {
      m.fixed_density = a->Number("density_kg_m3", Range::Closed(0, 2));
    } else if (a->Has("density_kg_m3")) {
      throw a->Detail("density_kg_m3",
                      "applies only with \"density_model\": \"fixed\" (the exponential model "
                      "computes the density from the height)");
    }
  }
  if (s->Has("inertia_error_kg_m2")) {
    const std::string key = "inertia_error_kg_m2";
    d.inertia_error_B = ReadSymmetric3(*s, key);
    const double m0 =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J_B + d.inertia_error_B).eigenvalues()(0);
    if (!(m0 > 0))
      throw s->Error(key, "an error keeping the true inertia J + dJ positive definite",
                     fmt::format("smallest principal moment of J + dJ {:.6g} kg m^2", m0));
  }
  return d;
}

// Section "control": law (7) gains and implementation. Gains are optional (a later `tune` picks
// them); `Scenario::control_gains_given` says whether they were given.
ControllerOptions ParseControl(const std::optional<Section>& s, bool* gains_given) {
  ControllerOptions c;
  *gains_given = false;
  if (!s) return c;
  s->AllowOnly({"k_a_Nm", "k_omega_Nms", "rate_Hz", "disturbances_known"});
  if (s->Has("k_a_Nm") != s->Has("k_omega_Nms"))
    throw InputError(s->file(), s->path(), "both 'k_a_Nm' and 'k_omega_Nms' or neither",
                     s->Has("k_a_Nm") ? "only 'k_a_Nm'" : "only 'k_omega_Nms'");
  if (s->Has("k_a_Nm")) {
    c.k_a = s->Number("k_a_Nm", ControllerOptions::kGainRange);
    c.k_omega = s->Number("k_omega_Nms", ControllerOptions::kGainRange);
    *gains_given = true;
  }
  c.rate = s->Number("rate_Hz", ControllerOptions::kRateRange, c.rate);
  c.disturbances_known = s->Bool("disturbances_known", false);
  return c;
}

// Section "simulation": integrator, outputs, initial error, and the layout of the wheel
// assembly (kept in this section for compatibility of the format; the assembly itself belongs
// to the spacecraft and every analysis uses it).
SimulationOptions ParseSimulation(const std::optional<Section>& s, const Wheels& wheels,
                                  WheelAssembly* assembly) {
  SimulationOptions o;
  *assembly = WheelAssembly::ThreeAxis(wheels);
  if (!s) return o;
  s->AllowOnly({"integrator", "step_s", "rel_tol", "output_interval_s",
                "initial_attitude_error_deg", "initial_rate_error_rad_s", "open_loop", "wheels",
                "pyramid_elevation_deg", "wheel_axes_B", "quantization_Nm"});
  o.integrator = s->Choice("integrator", {"rk4", "dormand_prince"}, std::string("rk4")) == "rk4"
                     ? Integrator::kRk4
                     : Integrator::kDormandPrince;
  o.step = s->Number("step_s", SimulationOptions::kStepRange, o.step);
  o.rel_tol = s->Number("rel_tol", SimulationOptions::kRelTolRange, o.rel_tol);
  o.output_interval =
      s->Number("output_interval_s", SimulationOptions::kOutputIntervalRange, o.output_interval);
  auto vec3 = [&](const std::string& key, double scale, Eigen::Vector3d* out) {
    if (!s->Has(key)) return;
    const auto v = ReadNumbers(s->Get(key), s->file(), s->PathOf(key), 3, "a vector [1, 2, 3]");
    *out = scale * Eigen::Vector3d(v[0], v[1], v[2]);
  };
  vec3("initial_attitude_error_deg", kRadPerDeg, &o.initial_attitude_error);
  vec3("initial_rate_error_rad_s", 1.0, &o.initial_rate_error);
  o.open_loop = s->Bool("open_loop", false);
  const std::string kind =
      s->Choice("wheels", {"three_axis", "pyramid4", "custom"}, std::string("three_axis"));
  if (kind != "custom" && s->Has("wheel_axes_B"))
    throw s->Detail("wheel_axes_B", "applies only with \"wheels\": \"custom\"");
  if (kind == "custom") {
    // One row per wheel: its spin direction in B (normalised here).
    const std::string key = "wheel_axes_B";
    const json& rows = s->Get(key);
    if (!rows.is_array() || rows.empty() || rows.size() > static_cast<std::size_t>(kMaxWheels))
      throw s->Error(key, fmt::format("an array of 1 to {} directions [x, y, z]", kMaxWheels),
                     DescribeJsonValue(rows));
    WheelAxes axes(3, static_cast<Eigen::Index>(rows.size()));
    for (std::size_t j = 0; j < rows.size(); ++j) {
      const auto v = ReadNumbers(rows[j], s->file(), JsonPathIndex(s->PathOf(key), j), 3,
                                 "a direction [x, y, z]");
      const Eigen::Vector3d a(v[0], v[1], v[2]);
      if (!(a.norm() > 0))
        throw InputError(s->file(), JsonPathIndex(s->PathOf(key), j), "a non-zero direction",
                         "[0, 0, 0]");
      axes.col(static_cast<Eigen::Index>(j)) = a.normalized();
    }
    *assembly = WheelAssembly::Custom(wheels, axes);
    try {
      assembly->Validate();
    } catch (const std::invalid_argument& e) {
      throw s->Detail(key, e.what());
    }
  }
  if (kind == "pyramid4") {
    *assembly = WheelAssembly::Pyramid4(
        wheels, s->Degrees("pyramid_elevation_deg", Range::Open(0, 90), 35.26438968275465));
  } else if (s->Has("pyramid_elevation_deg")) {
    throw s->Detail("pyramid_elevation_deg", "applies only with \"wheels\": \"pyramid4\"");
  }
  assembly->quantization = s->Number("quantization_Nm", Range::Closed(0, wheels.max_torque), 0.0);
  return o;
}

// Section "targets". Blur either as an image-velocity error or as smear in pixels; the line
// period of a TDI camera is the time the image takes to move one pixel, so it must agree with
// V = pixel pitch / line period (checked to 1%).
Targets ParseTargets(const std::optional<Section>& s, const Camera& cam) {
  Targets t;
  if (!s) return t;
  t.given = true;
  s->AllowOnly({"max_displacement_m", "max_image_velocity_error_m_s", "blur", "required_margin"});
  t.max_displacement = s->Number("max_displacement_m", Range::Above(0), t.max_displacement);
  t.required_margin = s->Number("required_margin", Range::Closed(0, 10), 0.0);
  s->AtMostOne("max_image_velocity_error_m_s", "blur");
  if (s->Has("max_image_velocity_error_m_s"))
    t.max_image_velocity_error = s->Number("max_image_velocity_error_m_s", Range::Above(0));
  if (const auto b = s->OptionalChild("blur")) {
    b->AllowOnly({"max_smear_px", "pixel_pitch_m", "tdi_stages", "line_period_s"});
    const double smear = b->Number("max_smear_px", Range::Above(0));
    const double pitch = b->Number("pixel_pitch_m", Range::Above(0));
    const double stages = b->Number("tdi_stages", Range::Closed(1, 1024), 1.0);
    if (stages != std::floor(stages))
      throw b->Error("tdi_stages", "a whole number of stages", Num(stages));
    const double v_line = pitch / cam.image_velocity;  // [s] one pixel at the required V
    const double line = b->Number("line_period_s", Range::Above(0), v_line);
    if (std::abs(line / v_line - 1.0) > 0.01)
      throw b->Error("line_period_s",
                     fmt::format("pixel_pitch_m / image_velocity_m_s = {:.6g} s (within 1%: the "
                                 "image moves one pixel per line)",
                                 v_line),
                     Num(line));
    t.max_image_velocity_error = smear * pitch / (stages * line);
  }
  return t;
}

// Section "tuning": options of the gain design (docs/tuning.md); defaults in TuningOptions.
TuningOptions ParseTuning(const std::optional<Section>& s) {
  TuningOptions o;
  if (!s) return o;
  s->AllowOnly({"safety_factor", "bandwidth_fraction", "zeta_min", "zeta_max", "k_a_min_Nm",
                "k_a_max_Nm", "k_omega_min_Nms", "k_omega_max_Nms", "agreement_tol",
                "sensitivity_interval_s", "solver"});
  o.safety_factor = s->Number("safety_factor", TuningOptions::kSafetyFactorRange, o.safety_factor);
  o.bandwidth_fraction =
      s->Number("bandwidth_fraction", TuningOptions::kBandwidthFractionRange, o.bandwidth_fraction);
  o.zeta_min = s->Number("zeta_min", TuningOptions::kZetaRange, o.zeta_min);
  o.zeta_max = s->Number("zeta_max", TuningOptions::kZetaRange, o.zeta_max);
  if (o.zeta_max < o.zeta_min)
    throw s->Error("zeta_max", fmt::format("a value >= zeta_min = {}", o.zeta_min),
                   Num(o.zeta_max));
  o.k_a_min = s->Number("k_a_min_Nm", TuningOptions::kGainBoundRange, o.k_a_min);
  o.k_a_max = s->Number("k_a_max_Nm", TuningOptions::kGainBoundRange, o.k_a_max);
  if (o.k_a_max <= o.k_a_min)
    throw s->Error("k_a_max_Nm", fmt::format("a value > k_a_min_Nm = {}", o.k_a_min),
                   Num(o.k_a_max));
  o.k_omega_min = s->Number("k_omega_min_Nms", TuningOptions::kGainBoundRange, o.k_omega_min);
  o.k_omega_max = s->Number("k_omega_max_Nms", TuningOptions::kGainBoundRange, o.k_omega_max);
  if (o.k_omega_max <= o.k_omega_min)
    throw s->Error("k_omega_max_Nms", fmt::format("a value > k_omega_min_Nms = {}", o.k_omega_min),
                   Num(o.k_omega_max));
  o.agreement_tol = s->Number("agreement_tol", TuningOptions::kAgreementTolRange, o.agreement_tol);
  o.sensitivity_interval = s->Number(
      "sensitivity_interval_s", TuningOptions::kSensitivityIntervalRange, o.sensitivity_interval);
  o.solver = s->Choice("solver", {"both", "nlopt", "ipopt"}, std::string("both"));
  return o;
}

// Section "propagation" (`propagate`, docs/propagation.md): the initial attitude (a unit
// quaternion q_FB or Euler angles of R_BF) and rate relative to the frame F, the wheel momenta
// (one per wheel of the assembly) and the span, step and output interval.
PropagationOptions ParsePropagation(const std::optional<Section>& s, int n_wheels) {
  PropagationOptions o;
  if (!s) return o;
  s->AllowOnly({"frame", "q_FB_wxyz", "euler_deg", "euler_sequence", "rate_rad_s",
                "wheel_momenta_Nms", "start_s", "duration_s", "step_s", "output_interval_s"});
  o.frame = s->Choice("frame", {"lvlh", "inertial"}, std::string("lvlh")) == "lvlh"
                ? AttitudeFrame::kLvlh
                : AttitudeFrame::kInertial;
  s->AtMostOne("q_FB_wxyz", "euler_deg");
  if (s->Has("euler_sequence") && !s->Has("euler_deg"))
    throw s->Detail("euler_sequence", "applies only with \"euler_deg\"");
  if (s->Has("q_FB_wxyz")) {
    const auto q = ReadNumbers(s->Get("q_FB_wxyz"), s->file(), s->PathOf("q_FB_wxyz"), 4,
                               "a unit quaternion [w, x, y, z]");
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (std::abs(norm - 1.0) > 1e-6)
      throw s->Error("q_FB_wxyz", "a unit quaternion [w, x, y, z] (norm within 1e-6 of 1)",
                     fmt::format("norm {:.9g}", norm));
    // JSON's w,x,y,z order meets Eigen's constructor (w, x, y, z) here.
    o.q_FB = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  } else if (s->Has("euler_deg")) {
    const auto a = ReadNumbers(s->Get("euler_deg"), s->file(), s->PathOf("euler_deg"), 3,
                               "angles [about x, about y, about z] in degrees");
    const EulerSequence seq =
        s->Choice("euler_sequence", {"321", "231"}, std::string("321")) == "321"
            ? EulerSequence::k321
            : EulerSequence::k231;
    const Eigen::Matrix3d R_BF =
        RotationFromEuler(seq, kRadPerDeg * Eigen::Vector3d(a[0], a[1], a[2]));
    o.q_FB = Eigen::Quaterniond(Eigen::Matrix3d(R_BF.transpose())).normalized();
  }
  if (s->Has("rate_rad_s")) {
    const auto w = ReadNumbers(s->Get("rate_rad_s"), s->file(), s->PathOf("rate_rad_s"), 3,
                               "a rate w_FB_B [x, y, z]");
    o.w_FB_B = Eigen::Vector3d(w[0], w[1], w[2]);
  }
  if (s->Has("wheel_momenta_Nms")) {
    const std::string key = "wheel_momenta_Nms";
    const auto h =
        ReadNumbers(s->Get(key), s->file(), s->PathOf(key), static_cast<std::size_t>(n_wheels),
                    fmt::format("one momentum per wheel ({} wheels)", n_wheels));
    o.wheel_momenta = Eigen::Map<const Eigen::VectorXd>(h.data(), n_wheels);
  }
  o.start = s->Number("start_s", PropagationOptions::kStartRange, o.start);
  o.duration =
      s->OptionalNumber("duration_s", PropagationOptions::kDurationRange).value_or(o.duration);
  o.step = s->Number("step_s", PropagationOptions::kStepRange, o.step);
  o.output_interval =
      s->Number("output_interval_s", PropagationOptions::kOutputIntervalRange, o.output_interval);
  return o;
}

// The propagation's steps against limits.max_simulation_steps, reported at step_s when it is
// finer than its default, else at duration_s (or the section, or the file without one).
void CheckPropagationWork(const Scenario& sc, const std::optional<Section>& s,
                          const std::string& file) {
  const PropagationOptions& o = sc.propagation;
  const double span = std::isnan(o.duration) ? sc.mission.orbit.period() : o.duration;
  try {
    o.CheckSteps(span);
  } catch (const WorkLimitError& e) {
    if (!s) throw InputError::Detail(file, "propagation", e.what());
    const bool finer = o.step < PropagationOptions{}.step && s->Has("step_s");
    const std::string_view key = finer ? "step_s" : s->Has("duration_s") ? "duration_s" : "";
    throw s->Detail(key, e.what());
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Scenario ParseScenario(const json& doc, const std::string& file,
                       const std::filesystem::path& base_dir, ScenarioUse use) {
  const Section top(doc, "", file);
  top.AllowOnly({"name", "description", "epoch_utc", "earth", "orbit", "satellite", "route",
                 "imaging", "limits", "disturbances", "targets", "control", "tuning", "simulation",
                 "propagation"});
  Scenario sc;
  sc.source = file;
  sc.name = top.String("name", std::filesystem::path(file).stem().string());
  sc.description = top.String("description", "");
  const bool dated = top.Has("epoch_utc");
  EarthOrientationParameters eop;
  sc.mission.earth = ParseEarth(top.OptionalChild("earth"), dated, &eop);
  if (dated) {
    try {
      sc.mission.epoch = MakeEpoch(ParseUtc(top.String("epoch_utc")), eop);
    } catch (const std::invalid_argument& e) {
      throw top.Detail("epoch_utc", e.what());
    }
  }
  // The imaging section is read first in a dated scenario: the Earth's tie (and an SGP4
  // orbit's) is frozen at the imaging start.
  sc.mission.imaging = ParseImaging(top.OptionalChild("imaging"), sc.mission.epoch);
  if (const auto route = top.OptionalChild("route"); route && route->Has("start")) {
    if (!sc.mission.epoch)
      throw route->Detail("start", "applies only to a dated scenario (give \"epoch_utc\")");
    if (const auto im = top.OptionalChild("imaging");
        im && im->Has("start_utc") && !sc.mission.imaging.auto_start)
      throw route->Detail("start", "conflicts with imaging.start_utc: give one of the two");
    sc.mission.imaging.auto_start = true;
  }
  if (sc.mission.epoch)
    sc.mission.earth = TiedEarth(sc.mission.earth, *sc.mission.epoch, sc.mission.imaging.start);
  sc.mission.orbit = ParseOrbit(top.Child("orbit"), sc.mission.earth, sc.mission.epoch);
  Wheels wheel_limits;
  sc.mission.spacecraft = ParseSatellite(top.Child("satellite"), &wheel_limits);
  if (use != ScenarioUse::kPropagation || top.Has("route"))
    sc.mission.route = ParseRoute(top.Child("route"), sc.mission.earth.ellipsoid, base_dir);
  sc.mission.limits = ParseLimits(top.OptionalChild("limits"), dated);
  sc.mission.disturbances =
      ParseDisturbances(top.OptionalChild("disturbances"), sc.mission.spacecraft.J_B);
  sc.mission.targets = ParseTargets(top.OptionalChild("targets"), sc.mission.spacecraft.camera);
  sc.mission.control = ParseControl(top.OptionalChild("control"), &sc.mission.control_gains_given);
  sc.tuning = ParseTuning(top.OptionalChild("tuning"));
  sc.simulation =
      ParseSimulation(top.OptionalChild("simulation"), wheel_limits, &sc.mission.spacecraft.wheels);
  sc.simulation.work = sc.mission.limits.work;
  const std::optional<Section> propagation = top.OptionalChild("propagation");
  sc.propagation = ParsePropagation(propagation, sc.mission.spacecraft.wheels.size());
  sc.propagation.work = sc.mission.limits.work;
  if (use == ScenarioUse::kImaging || use == ScenarioUse::kPasses)
    CheckScenarioWork(sc, top.OptionalChild("imaging"), top.OptionalChild("simulation"), file);
  else
    CheckPropagationWork(sc, propagation, file);
  if (use == ScenarioUse::kImaging && sc.mission.imaging.auto_start) return ResolveStart(sc);
  return sc;
}

Scenario LoadScenario(const std::filesystem::path& path, ScenarioUse use) {
  const std::string text = ReadTextFile(path);
  const json doc = ParseJsonText(text, path.string());
  Scenario sc = ParseScenario(doc, path.string(), path.parent_path(), use);
  sc.source_sha256 = Sha256Hex(text);  // what a report's provenance line names
  return sc;
}

nlohmann::json ScenarioWithGains(const nlohmann::json& doc, double k_a, double k_omega,
                                 const std::filesystem::path& from_dir,
                                 const std::filesystem::path& to_dir) {
  if (!doc.is_object()) throw std::invalid_argument("ScenarioWithGains: not a scenario object");
  if (!(std::isfinite(k_a) && k_a > 0 && std::isfinite(k_omega) && k_omega > 0))
    throw std::invalid_argument(
        fmt::format("ScenarioWithGains: gains must be finite and > 0, got k_a = {}, k_omega = {}",
                    k_a, k_omega));
  nlohmann::json out = doc;
  if (!out.contains("control") || !out["control"].is_object())
    out["control"] = nlohmann::json::object();
  out["control"]["k_a_Nm"] = k_a;
  out["control"]["k_omega_Nms"] = k_omega;
  if (out.contains("route") && out["route"].is_object() && out["route"].contains("file") &&
      out["route"]["file"].is_string()) {
    const std::filesystem::path file = out["route"]["file"].get<std::string>();
    if (file.is_relative()) {
      const std::filesystem::path target =
          std::filesystem::absolute(from_dir.empty() ? "." : from_dir) / file;
      const std::filesystem::path base = std::filesystem::absolute(to_dir.empty() ? "." : to_dir);
      const std::filesystem::path rel =
          target.lexically_normal().lexically_relative(base.lexically_normal());
      out["route"]["file"] = (rel.empty() ? target.lexically_normal() : rel).generic_string();
    }
  }
  return out;
}

}  // namespace acsroute
