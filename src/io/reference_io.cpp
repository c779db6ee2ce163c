#include "acsroute/io/reference_io.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <system_error>

#include "acsroute/io/input_error.hpp"

namespace acsroute {
namespace {
constexpr double kDeg = 180.0 / M_PI;
}

std::array<double, 4> QuaternionWxyz(const Eigen::Matrix3d& R_XY) {
  Eigen::Quaterniond q(R_XY);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return {q.w(), q.x(), q.y(), q.z()};
}

nlohmann::json ReferenceSummaryJson(const Scenario& sc, const ReferenceTrajectory& traj) {
  const ReferenceSummary s = Summarize(traj);
  nlohmann::json j;
  j["scenario"] = sc.name;
  j["route"] = sc.mission.route->Describe();
  j["duration_s"] = s.duration;
  j["route_length_m"] = s.route_length;
  j["max_off_nadir_deg"] = s.max_off_nadir * kDeg;
  j["min_sin_zeta"] = s.min_sin_zeta;
  j["max_reference_rate_rad_s"] = s.max_reference_rate;
  j["max_reference_acceleration_rad_s2"] = s.max_reference_acceleration;
  j["max_image_velocity_residual_m_s"] = s.max_image_velocity_residual;
  j["image_velocity_residual_relative"] =
      s.max_image_velocity_residual / sc.mission.spacecraft.camera.image_velocity;
  j["min_range_m"] = s.min_range;
  j["max_range_m"] = s.max_range;
  j["samples"] = s.samples;
  j["geometry_ok"] = !traj.failure.has_value();
  if (traj.failure) {
    const GeometryFailure& f = *traj.failure;
    j["geometry_failure"] = {{"kind", GeometryFailureName(f.kind)},
                             {"t_s", f.t},
                             {"p", f.p},
                             {"value", f.value},
                             {"limit", f.limit},
                             {"message", f.message}};
  } else {
    j["geometry_failure"] = nullptr;
  }
  return j;
}

std::string ReferenceSummaryText(const Scenario& sc, const ReferenceTrajectory& traj) {
  const ReferenceSummary s = Summarize(traj);
  std::string out;
  out += fmt::format("scenario   {}\n", sc.name);
  out += fmt::format("route      {}\n", sc.mission.route->Describe());
  out += fmt::format("span       {:.1f} s, {} samples, route length {:.1f} km\n", s.duration,
                     s.samples, s.route_length / 1e3);
  out += fmt::format("range      {:.1f} .. {:.1f} km\n", s.min_range / 1e3, s.max_range / 1e3);
  out += fmt::format("off-nadir  max {:.2f} deg (limit {:.2f} deg)\n", s.max_off_nadir * kDeg,
                     sc.mission.limits.max_off_nadir * kDeg);
  out += fmt::format("sin(zeta)  min {:.4f} (limit {:.4f})\n", s.min_sin_zeta,
                     sc.mission.limits.min_sin_zeta);
  out += fmt::format("rate       max |w_IR_R| {:.3e} rad/s, max |dw/dt| {:.3e} rad/s^2\n",
                     s.max_reference_rate, s.max_reference_acceleration);
  out += fmt::format("residual   constraints (2): {:.2e} m/s ({:.1e} of V)\n",
                     s.max_image_velocity_residual,
                     s.max_image_velocity_residual / sc.mission.spacecraft.camera.image_velocity);
  if (traj.failure)
    out += fmt::format("GEOMETRY FAILURE ({}): {}\n", GeometryFailureName(traj.failure->kind),
                       traj.failure->message);
  else
    out += "geometry   ok\n";
  return out;
}

void WriteReferenceCsv(const std::filesystem::path& path, const Scenario& sc,
                       const ReferenceTrajectory& traj) {
  const std::filesystem::path tmp = path.string() + ".partial";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw InputError::Detail(path.string(), "", "cannot open file for writing");
    fmt::print(f,
               "t_s,p,lat_deg,lon_deg,q_IR_w,q_IR_x,q_IR_y,q_IR_z,w_IR_R_x_rad_s,w_IR_R_y_rad_s,"
               "w_IR_R_z_rad_s,wdot_IR_R_x_rad_s2,wdot_IR_R_y_rad_s2,wdot_IR_R_z_rad_s2,range_m,"
               "off_nadir_deg,sin_zeta\n");
    std::array<double, 4> prev{1, 0, 0, 0};
    for (const ReferenceSample& s : traj.samples) {
      const Geodetic g = CartesianToGeodetic(sc.mission.earth.ellipsoid, s.p_EoT_E);
      std::array<double, 4> q = QuaternionWxyz(s.R_IR);
      // Keep the series continuous for plotting (q and -q are the same attitude).
      if (q[0] * prev[0] + q[1] * prev[1] + q[2] * prev[2] + q[3] * prev[3] < 0)
        for (double& c : q) c = -c;
      prev = q;
      fmt::print(
          f,
          "{:.3f},{:.12g},{:.9f},{:.9f},{:.12g},{:.12g},{:.12g},{:.12g},{:.9e},{:.9e},{:.9e},"
          "{:.9e},{:.9e},{:.9e},{:.3f},{:.6f},{:.9f}\n",
          s.t, s.p, g.lat * kDeg, g.lon * kDeg, q[0], q[1], q[2], q[3], s.w_IR_R.x(), s.w_IR_R.y(),
          s.w_IR_R.z(), s.wdot_IR_R.x(), s.wdot_IR_R.y(), s.wdot_IR_R.z(), s.range,
          s.off_nadir * kDeg, s.sin_zeta);
    }
    const bool bad = std::ferror(f) != 0;
    if (std::fclose(f) != 0 || bad) {
      std::remove(tmp.c_str());
      throw InputError::Detail(path.string(), "", "write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError::Detail(path.string(), "", "cannot move the finished file into place");
  }
}

}  // namespace acsroute
