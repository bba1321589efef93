#include "cli/controller_csv.h"

#include "cli/output_writers.h"

namespace dribble {

void WriteControllerCsv(const std::vector<ControllerSample>& log, std::ostream& out) {
  out << "time_s,true_ball_x_m,true_ball_y_m,true_ball_z_m,est_ball_x_m,est_ball_y_m,est_ball_z_m,"
         "est_filtered_ball_x_m,est_filtered_ball_y_m,est_filtered_ball_z_m,"
         "meas_ball_x_m,meas_ball_y_m,meas_ball_z_m,"
         "true_force_x_N,true_force_y_N,true_force_z_N,meas_force_x_N,meas_force_y_N,"
         "meas_force_z_N,filt_force_x_N,filt_force_y_N,filt_force_z_N,"
         "comp_force_x_N,comp_force_y_N,comp_force_z_N,"
         "true_torque_x_Nm,true_torque_y_Nm,true_torque_z_Nm,"
         "meas_torque_x_Nm,meas_torque_y_Nm,meas_torque_z_Nm,"
         "hand_accel_est_x_mps2,hand_accel_est_y_mps2,hand_accel_est_z_mps2,"
         "cmd_hand_x_m,cmd_hand_y_m,cmd_phi_rad,cmd_beta_rad,cmd_gamma_rad,in_contact\n";  // in_contact:
                                                                                           // 0
                                                                                           // flight,
                                                                                           // 1
                                                                                           // contact,
                                                                                           // 2
                                                                                           // contact
                                                                                           // located
                                                                                           // by eq.
                                                                                           // (18)
  for (const ControllerSample& s : log) {
    out << FormatFull(s.t);
    auto put = [&](const Eigen::Vector3d& v) {
      for (int i = 0; i < 3; ++i) out << ',' << FormatFull(v[i]);
    };
    put(s.true_ball);
    put(s.signals.ball_estimate);
    put(s.signals.filtered_ball_estimate);
    put(s.signals.measured_ball);
    put(s.true_contact.force);
    put(s.measurement.force);
    put(s.signals.filtered_wrench.head<3>());
    put(s.signals.compensated_wrench.head<3>());
    put(s.true_contact.torque);
    put(s.measurement.torque);
    put(s.signals.hand_acceleration_estimate);
    for (int k = 0; k < kNumHandCoordinates; ++k) out << ',' << FormatFull(s.command[k]);
    out << ',' << (s.signals.locating ? 2 : s.signals.in_contact ? 1 : 0) << '\n';
  }
}

nlohmann::json ClosedLoopMetricsToJson(const std::vector<ClosedLoopPeriodMetrics>& periods) {
  nlohmann::json list = nlohmann::json::array();
  for (const ClosedLoopPeriodMetrics& m : periods) {
    list.push_back({{"cycle", m.cycle},
                    {"t_start", m.t_start},
                    {"lateral_error_start", m.lateral_error_start},
                    {"max_estimate_error", m.max_estimate_error},
                    {"estimate_error_end", m.estimate_error_end},
                    {"max_filtered_error_late", m.max_filtered_error_late},
                    {"peak_normal_force", m.peak_normal_force},
                    {"peak_measured_normal_force", m.peak_measured_normal_force},
                    {"peak_filtered_normal_force", m.peak_filtered_normal_force},
                    {"max_abs_beta", m.max_abs_beta},
                    {"max_abs_gamma", m.max_abs_gamma}});
  }
  return list;
}

}  // namespace dribble
