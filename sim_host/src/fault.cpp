#include "qc/sim/fault.hpp"

#include <stdexcept>

namespace qc::sim {
namespace {
struct Entry {
  FaultKind kind;
  const char* name;
};
constexpr Entry kFaults[] = {
    {FaultKind::None, "none"},           {FaultKind::ImuNan, "imu-nan"},
    {FaultKind::ImuFrozen, "imu-frozen"}, {FaultKind::PoseStale, "pose-stale"},
    {FaultKind::PoseJump, "pose-jump"},   {FaultKind::RotorZero, "rotor-zero"},
    {FaultKind::RotorMax, "rotor-max"},   {FaultKind::DisturbanceX2, "disturbance-x2"},
    {FaultKind::TiltSaturation, "tilt-saturation"}, {FaultKind::UzSaturation, "uz-saturation"},
};
}  // namespace

FaultKind fault_by_name(const std::string& name) {
  for (const Entry& e : kFaults)
    if (name == e.name) return e.kind;
  throw std::invalid_argument(std::string("--fault must be one of ") + fault_names_help());
}

const char* fault_name(FaultKind k) {
  for (const Entry& e : kFaults)
    if (k == e.kind) return e.name;
  return "?";
}

const char* fault_names_help() {
  return "none|imu-nan|imu-frozen|pose-stale|pose-jump|rotor-zero|rotor-max|disturbance-x2|"
         "tilt-saturation|uz-saturation";
}

}  // namespace qc::sim
