#include "qc/sim/output.hpp"

#include <charconv>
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

// ",v" for each element, formatted as the stream's precision(7) default format ("%.7g") would,
// without the stream's per-number overhead.
constexpr int kCsvPrecision = 7;
char* put_number(char* p, double v) {
  return std::to_chars(p, p + 32, v, std::chars_format::general, kCsvPrecision).ptr;
}
template <std::size_t N> char* put(char* p, const std::array<double, N>& a) {
  for (double v : a) {
    *p++ = ',';
    p = put_number(p, v);
  }
  return p;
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
  f_ << kHeader;
}

void CsvWriter::write(const SilSample& s) {
  char line[2048];  // 45 numbers of at most 14 characters each, 8 flags, the mode
  char* p = put_number(line, s.t);
  p = put(p, s.x.euler);
  p = put(p, s.x.rate);
  p = put(p, s.x.pos);
  p = put(p, s.x.vel);
  p = put(p, s.ref_euler);
  p = put(p, s.ref_pos);
  p = put(p, s.err_pos);
  p = put(p, s.err_euler);
  p = put(p, s.u_cmd);
  p = put(p, s.rotor);
  p = put(p, s.d);
  p = put(p, s.d_hat);
  for (int b = 0; b < 8; ++b) {
    *p++ = ',';
    *p++ = static_cast<char>('0' + ((s.saturation >> b) & 1));
  }
  *p++ = ',';
  p = std::to_chars(p, p + 4, int(s.mode)).ptr;
  *p++ = '\n';
  f_.write(line, p - line);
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
    << "  \"pose_rate_hz\": " << s.pose_rate_hz << ",\n"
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
