#include "acsroute/io/propagation_io.hpp"

#include <string>
#include <vector>

#include "acsroute/io/csv.hpp"
#include "acsroute/io/json_number.hpp"

namespace acsroute {
namespace {
using detail::JsonNumber;
using detail::JsonVector;

// The one place the propagation's quaternions meet the JSON/CSV order w, x, y, z.
Eigen::Vector4d Wxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
}  // namespace

nlohmann::json PropagationSummaryJson(const Scenario& sc, const PropagationOptions& o,
                                      const PropagationSummary& s) {
  const DisturbanceModel& d = sc.mission.disturbances;
  return {{"scenario", sc.name},
          {"frame", AttitudeFrameName(o.frame)},
          {"gravity_gradient", d.gravity_gradient},
          {"aerodynamic", d.aerodynamic.enabled},
          {"start_s", JsonNumber(s.t_start)},
          {"end_s", JsonNumber(s.t_end)},
          {"duration_s", JsonNumber(s.t_end - s.t_start)},
          {"step_s", JsonNumber(o.step)},
          {"output_interval_s", JsonNumber(o.output_interval)},
          {"steps", s.steps},
          {"rows", s.rows},
          {"wheel_momenta_Nms", JsonVector(s.initial.h)},
          {"initial_q_IB_wxyz", JsonVector(Wxyz(s.initial.q_IB))},
          {"initial_w_IB_B_rad_s", JsonVector(s.initial.w_IB_B)},
          {"final_q_IB_wxyz", JsonVector(Wxyz(s.final.q_IB))},
          {"final_w_IB_B_rad_s", JsonVector(s.final.w_IB_B)},
          {"final_euler_321_BL_rad", JsonVector(s.final_row.euler_321_BL)},
          {"final_w_LB_B_rad_s", JsonVector(s.final_row.w_LB_B)},
          {"max_rate_rad_s", JsonNumber(s.max_rate)},
          {"H0_I_Nms", JsonVector(s.H0_I)},
          {"H_final_I_Nms", JsonVector(s.H_final_I)},
          {"max_momentum_drift_Nms", JsonNumber(s.max_momentum_drift)},
          {"kinetic_energy0_J", JsonNumber(s.energy0)},
          {"kinetic_energy_final_J", JsonNumber(s.energy_final)},
          {"max_energy_drift_J", JsonNumber(s.max_energy_drift)}};
}

PropagationCsvWriter::PropagationCsvWriter(const std::filesystem::path& path) : file_(path) {
  file_.Write(CsvRow({"t_s",
                      "q_IB_w",
                      "q_IB_x",
                      "q_IB_y",
                      "q_IB_z",
                      "w_IB_B_x_rad_s",
                      "w_IB_B_y_rad_s",
                      "w_IB_B_z_rad_s",
                      "roll_BL_rad",
                      "pitch_BL_rad",
                      "yaw_BL_rad",
                      "w_LB_B_x_rad_s",
                      "w_LB_B_y_rad_s",
                      "w_LB_B_z_rad_s",
                      "H_I_x_Nms",
                      "H_I_y_Nms",
                      "H_I_z_Nms",
                      "kinetic_energy_J",
                      "M_gg_x_Nm",
                      "M_gg_y_Nm",
                      "M_gg_z_Nm",
                      "M_aero_x_Nm",
                      "M_aero_y_Nm",
                      "M_aero_z_Nm"}));
}

void PropagationCsvWriter::Write(const PropagationRow& r) {
  std::vector<std::string> fields;
  fields.reserve(24);
  const auto add = [&](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) fields.push_back(CsvNumber(v[i]));
  };
  fields.push_back(CsvNumber(r.t));
  add(Wxyz(r.q_IB));
  add(r.w_IB_B);
  add(r.euler_321_BL);
  add(r.w_LB_B);
  add(r.H_I);
  fields.push_back(CsvNumber(r.kinetic_energy));
  add(r.gravity_gradient_B);
  add(r.aerodynamic_B);
  file_.Write(CsvRow(fields));
}

void PropagationCsvWriter::Finish() { file_.Commit(); }

}  // namespace acsroute
