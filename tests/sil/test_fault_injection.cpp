// Fault-injection SIL flights (scenario 2, flight set, rotors, 1 kHz / 250 Hz; fault at t = 8 s).
// Each case states the expected response; in every case every actuator command is finite.
// Timing expectations follow from TaskConfig: sample_hold_ticks = 50 (50 ms), frozen_imu_ticks =
// 250, loc_ticks = 50 (the 51st bad sample, at +50 ms, trips the hold); error bounds are the measured values (tools/fault_table.py) with margin.
#include <gtest/gtest.h>

#include <cmath>

#include "qc/app/failsafe.hpp"
#include "qc/sim/sil.hpp"

namespace {
using qc::app::FlightMode;
using qc::sim::FaultKind;

qc::sim::SilSummary fly(FaultKind kind, double duration_s, double flight_s = 20) {
  qc::sim::SilConfig c;
  c.scenario = 2;
  c.params = "flight";
  c.actuators = qc::sim::ActuatorMode::Rotors;
  c.duration_s = flight_s;
  c.metric_window_s = {5, flight_s};
  c.fault.kind = kind;
  c.fault.start_s = 8;
  c.fault.duration_s = duration_s;
  const qc::sim::SilSummary s = qc::sim::run_sil(c);
  EXPECT_TRUE(s.commands_finite);
  EXPECT_TRUE(s.finite);
  EXPECT_FALSE(s.diverged) << "diverged while Armed at " << s.diverged_at_s;
  return s;
}
}  // namespace

TEST(FaultInjection, ShortImuNanBurstIsRiddenThrough) {
  const auto s = fly(FaultKind::ImuNan, 0.02);  // 20 samples < 50-tick hold
  EXPECT_EQ(s.final_mode, int(FlightMode::Armed));
  EXPECT_LT(s.failsafe_time_s, 0.0);
  EXPECT_EQ(s.sensor_faults, 20u);
  for (double r : s.pos_rms) EXPECT_LT(r, 0.05);  // the tracking target still holds
}

TEST(FaultInjection, LongImuNanBurstStopsMotorsAfterTheHold) {
  const auto s = fly(FaultKind::ImuNan, 1.0);
  EXPECT_EQ(s.final_mode, int(FlightMode::Failsafe));
  EXPECT_NEAR(s.failsafe_time_s, 8.0 + 0.050, 1e-6);
}

TEST(FaultInjection, FrozenImuDetectedThenMotorsOff) {
  const auto s = fly(FaultKind::ImuFrozen, 1.0);
  EXPECT_EQ(s.final_mode, int(FlightMode::Failsafe));
  EXPECT_NEAR(s.failsafe_time_s, 8.0 + 0.25 + 0.05, 2e-3);
}

TEST(FaultInjection, StalePoseGivesControlledDescent) {
  const auto s = fly(FaultKind::PoseStale, 1.0, 30);
  EXPECT_EQ(s.final_mode, int(FlightMode::Descend));
  EXPECT_NEAR(s.failsafe_time_s, 8.0 + 0.050, 1e-6);
  EXPECT_LT(s.max_tilt_rad, 0.8);  // stays upright (0.785 rad tilt limit of the mission)
  // Drag-limited descent: (0.95 g - g)/a9 = -0.49/0.534 = -0.92 m/s (d6 compensated by the held
  // NDO estimate). Measured -0.90 m/s.
  EXPECT_NEAR(s.final_vz, -0.92, 0.1);
}

TEST(FaultInjection, PoseJumpIsGatedAndTreatedAsLoss) {
  const auto s = fly(FaultKind::PoseJump, 1.0, 30);
  EXPECT_EQ(s.final_mode, int(FlightMode::Descend));
  EXPECT_NEAR(s.failsafe_time_s, 8.0 + 0.050, 1e-6);
  EXPECT_GE(s.sensor_faults, 50u);
  EXPECT_NEAR(s.final_vz, -0.92, 0.1);
}

TEST(FaultInjection, ShortPoseJumpIsRiddenThrough) {
  const auto s = fly(FaultKind::PoseJump, 0.03);
  EXPECT_EQ(s.final_mode, int(FlightMode::Armed));
  for (double r : s.pos_rms) EXPECT_LT(r, 0.05);
}

TEST(FaultInjection, RotorStuckAtZeroOrMaxDetectedAsLossOfControl) {
  for (auto kind : {FaultKind::RotorZero, FaultKind::RotorMax}) {
    const auto s = fly(kind, 1.0);
    EXPECT_EQ(s.final_mode, int(FlightMode::Failsafe));
    // Measured 0.35-0.42 s from the fault to motors off (tilt > 1.2 rad, then 50 ms).
    EXPECT_GT(s.failsafe_time_s, 8.0);
    EXPECT_LT(s.failsafe_time_s, 8.6);
    EXPECT_DOUBLE_EQ(s.lost_control_at_s, s.failsafe_time_s);
  }
}

TEST(FaultInjection, TwiceThePapersDisturbancesStillTracked) {
  const auto s = fly(FaultKind::DisturbanceX2, 0);
  EXPECT_EQ(s.final_mode, int(FlightMode::Armed));
  // Measured max 0.90 m after t = 8 s; 2 x d4 peaks at 6 m/s^2 against U_z tan(0.785) = 6.8.
  EXPECT_LT(s.max_error_m, 1.5);
}

TEST(FaultInjection, LongTiltSaturationRecoversWithoutWindUp) {
  // +10 m setpoint step held 4 s: the tilt limit is active for seconds; then back.
  const auto s = fly(FaultKind::TiltSaturation, 4.0, 30);
  EXPECT_EQ(s.final_mode, int(FlightMode::Armed));
  EXPECT_LT(s.final_error_m, 0.05);  // measured 0.013 m over t in [28, 30] s
  EXPECT_LT(s.ndo_rms[3], 0.1);      // the position NDO did not wind up (bound 0.05 + transient)
}

TEST(FaultInjection, LongUzFloorSaturationRecovers) {
  // -15 m setpoint step held 3 s: the U_z floor is active while the vehicle is pulled down.
  const auto s = fly(FaultKind::UzSaturation, 3.0);
  EXPECT_EQ(s.final_mode, int(FlightMode::Armed));
  EXPECT_LT(s.final_error_m, 0.05);  // measured 0.013 m over t in [18, 20] s
}
