// The thin hardware abstraction the control task runs on (one interface, a backend per target:
// hal/host closes the loop with the software plant; hal/stm32f4 drives the board).
// Plain float data: what sensors deliver and motors take. Every call is bounded-time.
#pragma once
#include <cstdint>

namespace qc::hal {

struct ImuSample {
  std::uint64_t t_us = 0;
  float gyro[3] = {0, 0, 0};   // body rates p, q, r [rad/s]
  float accel[3] = {0, 0, 0};  // specific force [m/s^2]
  bool fresh = false;          // a new sample since the last read
};

// External pose feed (motion capture or companion computer): position, velocity, attitude.
struct PoseSample {
  std::uint64_t t_us = 0;
  float pos[3] = {0, 0, 0};    // [m], z up
  float vel[3] = {0, 0, 0};    // [m/s]
  float euler[3] = {0, 0, 0};  // phi, theta, psi [rad]
  bool fresh = false;
};

struct ActuatorCommand {
  float rotor_rad_s[4] = {0, 0, 0, 0};  // W1..W4; what ESCs are driven to
  float u[4] = {0, 0, 0, 0};            // U1..U4 behind them (used by ideal-actuator SIL)
  bool armed = false;
};

// One compact record per tick, drained outside the ISR.
struct TelemetryRecord {
  std::uint32_t tick = 0;
  float t_s = 0;
  float euler[3], euler_rate[3], pos[3], vel[3];  // the estimate the laws used
  float ref_euler[3], ref_pos[3];
  float u_cmd[4], rotor[4];
  float d_hat[6];
  float s_att[3], s_pos[3];
  // Saturation bits: 0 roll/pitch, 1 yaw, 2 thrust low, 3 thrust high (mixer); 4 Uz floor,
  // 5 tilt limit (Eq.(39)); 6 attitude-law output limit, 7 position-law output limit.
  std::uint8_t saturation = 0;
  std::uint8_t mode = 0;        // app::FlightMode
  std::uint32_t sensor_faults = 0;
  std::uint32_t cycles = 0;
};

class Hal {
 public:
  virtual ~Hal() = default;
  virtual std::uint64_t micros() = 0;
  virtual std::uint32_t cycle_count() = 0;  // free-running CPU cycle counter (DWT on the board)
  virtual void read_imu(ImuSample& out) = 0;
  virtual void read_pose(PoseSample& out) = 0;
  virtual void write_actuators(const ActuatorCommand& cmd) = 0;
  virtual void write_telemetry(const TelemetryRecord& rec) = 0;
  virtual void kick_watchdog() = 0;
};

}  // namespace qc::hal
