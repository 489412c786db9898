// Fault injection for SIL flights: what is injected, when, and where (sensors in the host HAL,
// actuators in the plant, the environment in the disturbance model, commands in the task).
#pragma once
#include <string>

namespace qc::sim {

enum class FaultKind {
  None,
  ImuNan,          // gyro samples NaN/Inf during the window
  ImuFrozen,       // gyro repeats the sample taken at the window start (stuck sensor)
  PoseStale,       // no pose samples during the window
  PoseJump,        // pose position offset by 3 m in x during the window
  RotorZero,       // rotor 1 stuck at 0 rad/s from the window start (for good)
  RotorMax,        // rotor 1 stuck at its maximum speed from the window start
  DisturbanceX2,   // the scenario's disturbances doubled (whole flight)
  TiltSaturation,  // setpoint offset +10 m in x during the window: tilt limit held for seconds
  UzSaturation,    // setpoint offset -15 m in z during the window: U_z floor held for seconds
};

struct FaultSpec {
  FaultKind kind = FaultKind::None;
  double start_s = 8.0;
  double duration_s = 1.0;
  bool active(double t) const { return kind != FaultKind::None && t >= start_s && t < start_s + duration_s; }
  bool started(double t) const { return kind != FaultKind::None && t >= start_s; }
};

// "none", "imu-nan", ... ; throws std::invalid_argument for an unknown name.
FaultKind fault_by_name(const std::string& name);
const char* fault_name(FaultKind k);
const char* fault_names_help();

}  // namespace qc::sim
