#include "qc/sim/output.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace qc::sim {
namespace {

const char* kHeader =
    "t,phi,theta,psi,phi_dot,theta_dot,psi_dot,x,y,z,vx,vy,vz,"
    "phi_d,theta_d,psi_d,x_d,y_d,z_d,e_x,e_y,e_z,e_phi,e_theta,e_psi,"
    "U1,U2,U3,U4,W1,W2,W3,W4,d1,d2,d3,d4,d5,d6,dhat1,dhat2,dhat3,dhat4,dhat5,dhat6,"
    "sat_rp,sat_yaw,sat_thrust_low,sat_thrust_high,sat_uz_floor,sat_tilt,sat_att_law,sat_pos_law,mode\n";

template <std::size_t N> void put(std::ostream& o, const std::array<double, N>& a) {
  for (double v : a) o << ',' << v;
}

template <std::size_t N> std::string json_array(const std::array<double, N>& a) {
  std::ostringstream o;
  o.precision(9);
  o << '[';
  for (std::size_t i = 0; i < N; ++i) o << (i ? ", " : "") << a[i];
  o << ']';
  return o.str();
}

const char* mode_name(int m) {
  static const char* names[] = {"disarmed", "armed", "descend", "failsafe"};
  return m >= 0 && m < 4 ? names[m] : "?";
}

const char* actuator_name(ActuatorMode m) { return m == ActuatorMode::Ideal ? "ideal" : "rotors"; }

}  // namespace

CsvWriter::CsvWriter(const std::string& path) : f_(path) {
  if (!f_) throw std::runtime_error("cannot open " + path);
  f_.precision(7);
  f_ << kHeader;
}

void CsvWriter::write(const SilSample& s) {
  f_ << s.t;
  put(f_, s.x.euler);
  put(f_, s.x.rate);
  put(f_, s.x.pos);
  put(f_, s.x.vel);
  put(f_, s.ref_euler);
  put(f_, s.ref_pos);
  put(f_, s.err_pos);
  put(f_, s.err_euler);
  put(f_, s.u_cmd);
  put(f_, s.rotor);
  put(f_, s.d);
  put(f_, s.d_hat);
  for (int b = 0; b < 8; ++b) f_ << ',' << ((s.saturation >> b) & 1);
  f_ << ',' << int(s.mode) << '\n';
}

std::string summary_json(const SilConfig& c, const SilSummary& s) {
  std::ostringstream o;
  o.precision(9);
  o << "{\n"
    << "  \"scenario\": " << c.scenario << ",\n"
    << "  \"controller\": \"" << c.controller << "\",\n"
    << "  \"params\": \"" << c.params << "\",\n"
    << "  \"actuators\": \"" << actuator_name(c.actuators) << "\",\n"
    << "  \"scalar\": \"" << (c.double_scalar ? "double" : "float") << "\",\n"
    << "  \"rate_inner_hz\": " << s.rate_inner_hz << ",\n"
    << "  \"rate_outer_hz\": " << s.rate_outer_hz << ",\n"
    << "  \"duration_s\": " << c.duration_s << ",\n"
    << "  \"seed\": " << c.seed << ",\n"
    << "  \"finite\": " << (s.finite ? "true" : "false") << ",\n"
    << "  \"diverged\": " << (s.diverged ? "true" : "false") << ",\n"
    << "  \"diverged_at_s\": " << s.diverged_at_s << ",\n"
    << "  \"metric_window_s\": " << json_array(s.window) << ",\n"
    << "  \"position_rms_m\": " << json_array(s.pos_rms) << ",\n"
    << "  \"position_max_m\": " << json_array(s.pos_max) << ",\n"
    << "  \"attitude_rms_rad\": " << json_array(s.att_rms) << ",\n"
    << "  \"position_iae_m_s\": " << json_array(s.pos_iae) << ",\n"
    << "  \"attitude_iae_rad_s\": " << json_array(s.att_iae) << ",\n"
    << "  \"attitude_max_rad\": " << json_array(s.att_max) << ",\n"
    << "  \"control_effort\": " << json_array(s.u_effort) << ",\n"
    << "  \"ndo_rms\": " << json_array(s.ndo_rms) << ",\n"
    << "  \"saturation_fraction\": " << s.saturation_fraction << ",\n"
    << "  \"settling_tolerance_m\": " << c.settling_tolerance_m << ",\n"
    << "  \"settling_time_s\": " << (s.settling_time_s < 0 ? std::string("null") : std::to_string(s.settling_time_s)) << ",\n"
    << "  \"sensor_faults\": " << s.sensor_faults << ",\n"
    << "  \"fault\": \"" << fault_name(c.fault.kind) << "\",\n"
    << "  \"fault_window_s\": [" << c.fault.start_s << ", " << c.fault.start_s + c.fault.duration_s << "],\n"
    << "  \"lost_control_at_s\": " << (s.lost_control_at_s < 0 ? std::string("null") : std::to_string(s.lost_control_at_s)) << ",\n"
    << "  \"commands_finite\": " << (s.commands_finite ? "true" : "false") << ",\n"
    << "  \"failsafe_time_s\": " << (s.failsafe_time_s < 0 ? std::string("null") : std::to_string(s.failsafe_time_s)) << ",\n"
    << "  \"final_mode\": \"" << mode_name(s.final_mode) << "\",\n"
    << "  \"max_error_after_fault_start_m\": " << s.max_error_m << ",\n"
    << "  \"final_error_m\": " << s.final_error_m << ",\n"
    << "  \"max_tilt_rad\": " << s.max_tilt_rad << ",\n"
    << "  \"final_vz_m_s\": " << s.final_vz << ",\n"
    << "  \"ticks\": " << s.ticks << "\n"
    << "}\n";
  return o.str();
}

void write_summary_json(const std::string& path, const SilConfig& cfg, const SilSummary& s) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  f << summary_json(cfg, s);
}

std::string summary_line(const SilConfig& c, const SilSummary& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "scenario=%d params=%s actuators=%s inner=%.0fHz outer=%.0fHz finite=%s "
                "pos_rms=[%.4f %.4f %.4f]m att_rms=[%.4f %.4f %.4f]rad sat=%.3f settle=%.2fs",
                c.scenario, c.params.c_str(), actuator_name(c.actuators), s.rate_inner_hz, s.rate_outer_hz,
                s.finite && !s.diverged && s.lost_control_at_s < 0 ? "yes" : "NO", s.pos_rms[0], s.pos_rms[1], s.pos_rms[2], s.att_rms[0],
                s.att_rms[1], s.att_rms[2], s.saturation_fraction, s.settling_time_s);
  return buf;
}

}  // namespace qc::sim
