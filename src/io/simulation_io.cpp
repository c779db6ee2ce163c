#include "acsroute/io/simulation_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <system_error>

#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_number.hpp"

namespace acsroute {
namespace {
using detail::JsonNumber;
using detail::JsonVector;
}  // namespace

nlohmann::json SimulationSummaryJson(const Scenario& sc, const ControllerOptions& ctl,
                                     const SimulationSummary& s) {
  nlohmann::json j;
  j["scenario"] = sc.name;
  j["k_a_Nm"] = JsonNumber(ctl.k_a);
  j["k_omega_Nms"] = JsonNumber(ctl.k_omega);
  j["max_attitude_error_rad"] = JsonVector(s.max_attitude_error);
  j["max_rate_error_rad_s"] = JsonVector(s.max_rate_error);
  j["max_displacement_m"] = JsonNumber(s.max_displacement);
  j["max_image_velocity_error_along_m_s"] = JsonNumber(s.max_dV_along);
  j["max_image_velocity_error_cross_m_s"] = JsonNumber(s.max_dV_cross);
  j["saturated_fraction"] = JsonNumber(s.saturated_fraction);
  j["deadband_fraction"] = JsonNumber(s.deadband_fraction);
  j["momentum_saturated_fraction"] = JsonNumber(s.momentum_saturated_fraction);
  nlohmann::json h = nlohmann::json::array();
  for (int i = 0; i < s.max_wheel_momentum.size(); ++i)
    h.push_back(JsonNumber(s.max_wheel_momentum[i]));
  j["max_wheel_momentum_Nms"] = h;
  j["max_lost_torque_Nm"] = JsonNumber(s.max_lost_torque);
  j["steps"] = s.steps;
  j["rejected_steps"] = s.rejected_steps;
  j["duration_s"] = JsonNumber(s.duration);
  j["failure"] = s.failure ? nlohmann::json(*s.failure) : nlohmann::json();
  return j;
}

std::string SimulationSummaryText(const Scenario& sc, const ControllerOptions& ctl,
                                  const SimulationSummary& s) {
  std::string o =
      fmt::format("scenario      {}\ngains         k_a = {:.4g} N m, k_omega = {:.4g} N m s\n",
                  sc.name, ctl.k_a, ctl.k_omega);
  o += fmt::format("span          {:.1f} s, {} integrator steps\n", s.duration, s.steps);
  o += fmt::format("attitude err  max |alpha| = {:.3e}, {:.3e}, {:.3e} rad (2-3-1)\n",
                   s.max_attitude_error.x(), s.max_attitude_error.y(), s.max_attitude_error.z());
  o += fmt::format("rate err      max |w_rel| = {:.3e}, {:.3e}, {:.3e} rad/s\n",
                   s.max_rate_error.x(), s.max_rate_error.y(), s.max_rate_error.z());
  o += fmt::format("displacement  max {:.3f} m\n", s.max_displacement);
  o += fmt::format("image vel err max |dV2| (along) {:.3e} m/s, |dV3| (cross) {:.3e} m/s\n",
                   s.max_dV_along, s.max_dV_cross);
  o += fmt::format(
      "actuators     saturated {:.1f}%, deadband {:.1f}%, momentum-saturated {:.1f}% of "
      "updates; max lost torque {:.3e} N m\n",
      100 * s.saturated_fraction, 100 * s.deadband_fraction, 100 * s.momentum_saturated_fraction,
      s.max_lost_torque);
  if (s.failure) o += fmt::format("FAILURE       {}\n", *s.failure);
  return o;
}

SimulationCsvWriter::SimulationCsvWriter(const std::filesystem::path& path, int n_wheels)
    : path_(path), tmp_(path.string() + ".partial") {
  f_ = std::fopen(tmp_.c_str(), "w");
  if (!f_) throw InputError::Detail(path.string(), "", "cannot open file for writing");
  std::string header =
      "t_s,alpha1_rad,alpha2_rad,alpha3_rad,w_rel_x_rad_s,w_rel_y_rad_s,w_rel_z_rad_s,"
      "displacement_m,dV_along_m_s,dV_cross_m_s,M_cmd_x_Nm,M_cmd_y_Nm,M_cmd_z_Nm,"
      "M_applied_x_Nm,M_applied_y_Nm,M_applied_z_Nm";
  for (int i = 0; i < n_wheels; ++i) header += fmt::format(",h_{}_Nms", i + 1);
  header += ",torque_saturated,in_deadband,momentum_saturated,lyapunov_J\n";
  std::fputs(header.c_str(), f_);
}

SimulationCsvWriter::~SimulationCsvWriter() {
  if (f_) {
    std::fclose(f_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void SimulationCsvWriter::Write(const SimulationRow& r) {
  fmt::print(f_,
             "{:.4f},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6f},{:.9e},{:.9e},{:.6e},{:.6e},"
             "{:.6e},{:.6e},{:.6e},{:.6e}",
             r.t, r.euler_231.x(), r.euler_231.y(), r.euler_231.z(), r.w_RC_C.x(), r.w_RC_C.y(),
             r.w_RC_C.z(), r.displacement, r.dV_along, r.dV_cross, r.commanded_B.x(),
             r.commanded_B.y(), r.commanded_B.z(), r.applied_B.x(), r.applied_B.y(),
             r.applied_B.z());
  for (int i = 0; i < r.h.size(); ++i) fmt::print(f_, ",{:.9e}", r.h[i]);
  fmt::print(f_, ",{},{},{},{:.9e}\n", int(r.torque_saturated), int(r.in_deadband),
             int(r.momentum_saturated), r.lyapunov);
}

void SimulationCsvWriter::Finish() {
  const bool bad = std::ferror(f_) != 0;
  const int rc = std::fclose(f_);
  f_ = nullptr;
  std::error_code ec;
  if (bad || rc != 0) {
    std::filesystem::remove(tmp_, ec);
    throw InputError::Detail(path_.string(), "", "write failed");
  }
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    std::filesystem::remove(tmp_, ec);
    throw InputError::Detail(path_.string(), "", "cannot move the finished file into place");
  }
}

}  // namespace acsroute
