// Arming state machine with failsafe (pure, host-testable; stepped once per control tick).
//   Disarmed --arm request rising edge & healthy & link ok--> Armed
//   Armed --kill--> Disarmed
//   Armed --IMU fault, control failsafe--> FailsafeIdle (motors at idle)
//   A stale or bad pose link while Armed does not leave Armed here: the control task's own pose
//   timeout (app/failsafe.hpp) flies the controlled descent, and its Failsafe comes back as
//   control_ok = false.
//   FailsafeIdle --healthy again within `recover_ms` & arm still requested--> Armed
//   FailsafeIdle --after `idle_ms`, or kill--> Disarmed
//   any --fault (hard fault record, clock fault in flight build, watchdog reset)--> Locked
// Locked never re-arms until reset with the fault cleared. Arming needs a fresh rising edge
// of the arm request, so a request held through a failsafe-disarm does not re-arm by itself.
#pragma once
#include <cstdint>

namespace qc::hal::stm32f4 {

enum class ArmState : std::uint8_t { Disarmed = 0, Armed = 1, FailsafeIdle = 2, Locked = 3 };
enum class MotorOutput : std::uint8_t { Stop, Idle, Command };

struct ArmingInputs {
  bool arm_request = false;  // from the pose link (frame flag) or a switch
  bool kill = false;
  bool link_ok = false;      // pose frames fresh and the CRC error rate low
  bool imu_ok = false;       // data-ready samples arriving and plausible
  bool control_ok = true;    // ControlTask not in its own failsafe
  bool fault = false;        // latched fault: Locked
};

struct ArmingConfig {
  std::uint32_t idle_ms = 2000;   // failsafe idle time before the disarm
};

class ArmingStateMachine {
 public:
  explicit ArmingStateMachine(const ArmingConfig& cfg = {}) : cfg_(cfg) {}

  ArmState step(const ArmingInputs& in, std::uint32_t dt_ms) {
    const bool edge = in.arm_request && !last_request_;
    last_request_ = in.arm_request;
    const bool healthy = in.imu_ok && in.control_ok;
    if (in.fault) state_ = ArmState::Locked;
    switch (state_) {
      case ArmState::Locked:
        break;
      case ArmState::Disarmed:
        if (edge && healthy && in.link_ok && !in.kill) state_ = ArmState::Armed;
        break;
      case ArmState::Armed:
        if (in.kill) state_ = ArmState::Disarmed;
        else if (!in.arm_request) state_ = ArmState::Disarmed;
        else if (!healthy) { state_ = ArmState::FailsafeIdle; idle_elapsed_ms_ = 0; ++failsafes_; }
        break;
      case ArmState::FailsafeIdle:
        idle_elapsed_ms_ += dt_ms;
        if (in.kill || !in.arm_request || idle_elapsed_ms_ >= cfg_.idle_ms) state_ = ArmState::Disarmed;
        else if (healthy && in.link_ok) state_ = ArmState::Armed;
        break;
    }
    return state_;
  }

  ArmState state() const { return state_; }
  MotorOutput output() const {
    return state_ == ArmState::Armed ? MotorOutput::Command
         : state_ == ArmState::FailsafeIdle ? MotorOutput::Idle : MotorOutput::Stop;
  }
  std::uint32_t failsafes() const { return failsafes_; }

 private:
  ArmingConfig cfg_;
  ArmState state_ = ArmState::Disarmed;
  bool last_request_ = false;
  std::uint32_t idle_elapsed_ms_ = 0, failsafes_ = 0;
};

}  // namespace qc::hal::stm32f4
