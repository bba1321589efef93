#include "cli/output_writers.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "cli/atomic_file.h"

namespace dribble {

std::string FormatFull(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string FormatShort(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

namespace {

std::string Num(double v) { return FormatFull(v); }

// JSON has no inf/nan: those become null.
nlohmann::json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

void WriteTrajectoryCsv(const std::vector<TrajectorySample>& samples, std::ostream& out) {
  out << "time_s,mode,at_event,"
         "ball_x_m,ball_y_m,ball_z_m,ball_vx_mps,ball_vy_mps,ball_vz_mps,"
         "ball_qw,ball_qx,ball_qy,ball_qz,ball_wx_radps,ball_wy_radps,ball_wz_radps,"
         "hand_x_m,hand_y_m,hand_z_m,hand_vx_mps,hand_vy_mps,hand_vz_mps,"
         "hand_normal_x,hand_normal_y,hand_normal_z,"
         "floor_normal_force_N,floor_tangential_x_N,floor_tangential_y_N,"
         "finger_normal_force_N,finger_force_x_N,finger_force_y_N,finger_force_z_N,"
         "hand_power_W,arc_length_m,deflection_m,finger_energy_J,clamp_stress_Pa\n";
  for (const TrajectorySample& s : samples) {
    const auto& p = s.state;
    const auto& c = s.contact;
    std::ostringstream row;
    row << Num(s.t) << ',' << ToString(s.mode) << ',' << (s.at_event ? 1 : 0);
    for (int i = 0; i < 3; ++i) row << ',' << Num(p.position[i]);
    for (int i = 0; i < 3; ++i) row << ',' << Num(p.velocity[i]);
    for (int i = 0; i < 4; ++i) row << ',' << Num(p.quaternion[i]);
    for (int i = 0; i < 3; ++i) row << ',' << Num(p.angular_velocity[i]);
    for (int i = 0; i < 3; ++i) row << ',' << Num(p.hand.position[i]);
    for (int i = 0; i < 3; ++i) row << ',' << Num(p.hand.velocity[i]);
    for (int i = 0; i < 3; ++i) row << ',' << Num(c.finger_normal_world[i]);
    row << ',' << Num(c.floor_normal_force) << ',' << Num(c.floor_tangential_force.x()) << ','
        << Num(c.floor_tangential_force.y()) << ',' << Num(c.finger_normal_force);
    for (int i = 0; i < 3; ++i) row << ',' << Num(c.finger_force[i]);
    row << ',' << Num(c.hand_power) << ',' << Num(c.arc_length) << ',' << Num(c.deflection) << ','
        << Num(c.finger_elastic_energy) << ',' << Num(s.clamp_stress) << '\n';
    out << row.str();
  }
}

void WriteEventsCsv(const DribbleModel& model, const std::vector<EventRecord>& events,
                    std::ostream& out) {
  out << "time_s,guard,direction,action,contact,mode_before,mode_after";
  for (const std::string& name : model.layout().names) out << ',' << name;
  out << '\n';
  for (const EventRecord& e : events) {
    out << Num(e.t) << ',' << ToString(e.guard) << ',' << e.direction << ',' << ToString(e.action)
        << ',' << (e.at_finger ? "finger" : "floor") << ',' << ToString(e.mode_before) << ','
        << ToString(e.mode_after);
    for (double v : e.state) out << ',' << Num(v);
    out << '\n';
  }
}

nlohmann::json PeriodMetricsToJson(const PeriodMetrics& m, const StateLayout& layout) {
  nlohmann::json state = nlohmann::json::object();
  for (std::size_t i = 0; i < m.state_start.size() && i < layout.names.size(); ++i) {
    state[layout.names[i]] = m.state_start[i];
  }
  return {
      {"cycle", m.index},
      {"t_start", m.t_start},
      {"t_end", m.t_end},
      {"state_start", state},
      {"mode_start", ToString(m.mode_start)},
      {"ball_height_start", m.ball_height_start},
      {"ball_velocity_start", m.ball_velocity_start},
      {"contact_time_hand", m.contact_time_hand},
      {"contact_time_floor", m.contact_time_floor},
      {"hand_contacts", m.hand_contacts},
      {"floor_contacts", m.floor_contacts},
      {"peak_power", m.peak_power},
      {"min_power", m.min_power},
      {"energy_per_cycle", m.energy_per_cycle},
      {"peak_finger_energy", m.peak_finger_energy},
      {"peak_hand_force", m.peak_hand_force},
      {"peak_floor_force", m.peak_floor_force},
      {"apex_height", JsonNumber(m.apex_height)},
      {"peak_deflection", m.peak_deflection},
      {"deflection_ratio", m.deflection_ratio},
      {"max_stress", m.max_stress},
      {"stress_safety_factor", JsonNumber(m.stress_safety_factor)},
      {"floor_damping_loss", m.floor_damping_loss},
      {"finger_damping_loss", m.finger_damping_loss},
      {"friction_work", m.friction_work},
      {"linear_theory_exceeded", m.linear_theory_exceeded},
  };
}

namespace {

// A table cell of `width` characters: "-" for a value a cycle does not
// have (an infinite safety factor, no apex), never "inf" or "nan".
std::string Cell(double value, int width, int decimals) {
  char text[32];
  if (std::isfinite(value)) {
    std::snprintf(text, sizeof text, "%*.*f", width, decimals, value);
  } else {
    std::snprintf(text, sizeof text, "%*s", width, "-");
  }
  return text;
}

}  // namespace

void PrintPeriodTable(const std::vector<PeriodMetrics>& periods, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line, "%5s %9s %9s %9s %8s %8s %8s %8s %8s %7s %7s %7s %8s %6s\n",
                "cycle", "t [s]", "z [m]", "vz [m/s]", "Tc_h[ms]", "Tc_f[ms]", "F_h [N]", "F_f [N]",
                "P_pk [W]", "E [J]", "apex[m]", "d [mm]", "s [MPa]", "SF");
  out << line;
  bool unloaded = false;
  for (const PeriodMetrics& m : periods) {
    unloaded = unloaded || !std::isfinite(m.stress_safety_factor);
    std::snprintf(line, sizeof line,
                  "%5d %9.4f %9.5f %9.5f %8.2f %8.2f %8.1f %8.1f %8.1f %7.3f %s %7.2f %8.1f %s\n",
                  m.index, m.t_start, m.ball_height_start, m.ball_velocity_start,
                  1e3 * m.contact_time_hand, 1e3 * m.contact_time_floor, m.peak_hand_force,
                  m.peak_floor_force, m.peak_power, m.energy_per_cycle,
                  Cell(m.apex_height, 7, 4).c_str(), 1e3 * m.peak_deflection, 1e-6 * m.max_stress,
                  Cell(m.stress_safety_factor, 6, 2).c_str());
    out << line;
  }
  if (unloaded) out << "SF -: no hand contact in the cycle, nothing stresses the strip\n";
}

void WriteTextFile(const std::string& path, const std::string& text) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  WriteFileAtomically(path, text);
}

}  // namespace dribble
