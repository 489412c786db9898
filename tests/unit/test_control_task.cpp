// ControlTask (the ISR body): bad or missing samples are rejected and counted, the last good
// estimate is held for sample_hold_ticks, then the task fails safe (motors off, disarmed).
#include <gtest/gtest.h>

#include <cmath>

#include "qc/app/control_task.hpp"

namespace {
class ScriptedHal final : public qc::hal::Hal {
 public:
  enum class Feed { Good, NaN, Silent };
  Feed imu = Feed::Good, pose = Feed::Good;
  qc::hal::ActuatorCommand last{};
  std::uint32_t kicks = 0;

  std::uint64_t micros() override { return 0; }
  std::uint32_t cycle_count() override { return c_ += 100; }
  void read_imu(qc::hal::ImuSample& s) override {
    s.fresh = imu != Feed::Silent;
    s.gyro[0] = imu == Feed::NaN ? NAN : 0.0f;
  }
  void read_pose(qc::hal::PoseSample& s) override {
    s.fresh = pose != Feed::Silent;
    s.pos[0] = pose == Feed::NaN ? INFINITY : 0.0f;
  }
  void write_actuators(const qc::hal::ActuatorCommand& c) override { last = c; }
  void write_telemetry(const qc::hal::TelemetryRecord&) override {}
  void kick_watchdog() override { ++kicks; }

 private:
  std::uint32_t c_ = 0;
};

struct Fixture {
  ScriptedHal hal;
  qc::app::TaskConfig cfg;
  qc::app::ControlTask<float> task;
  Fixture() : task(hal, qc::flight_params<float>(), make_cfg()) { task.arm(); }
  static qc::app::TaskConfig make_cfg() {
    qc::app::TaskConfig c;
    c.inner_rate_hz = 1000;
    c.outer_divider = 4;
    c.sample_hold_ticks = 20;
    c.cycle_budget = 150;
    return c;
  }
  void run(int n) {
    for (int k = 0; k < n; ++k) task.tick();
  }
};

void expect_finite_command(const qc::hal::ActuatorCommand& c) {
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(c.rotor_rad_s[i]));
    EXPECT_TRUE(std::isfinite(c.u[i]));
  }
}
}  // namespace

TEST(ControlTask, HealthyFeedsFly) {
  Fixture f;
  f.run(100);
  EXPECT_EQ(f.task.mode(), qc::app::FlightMode::Armed);
  EXPECT_TRUE(f.hal.last.armed);
  EXPECT_GT(f.hal.last.rotor_rad_s[0], 100.0f);
  EXPECT_EQ(f.hal.kicks, 100u);
  EXPECT_EQ(f.task.stats().max_cycles, 100u);  // the HAL's counter advances 100 per read
  EXPECT_EQ(f.task.stats().overruns, 0u);
}

TEST(ControlTask, NanImuIsRejectedHeldThenFailsafe) {
  Fixture f;
  f.run(10);
  f.hal.imu = ScriptedHal::Feed::NaN;
  f.run(20);  // within the hold: still flying on the last good gyro sample
  EXPECT_EQ(f.task.mode(), qc::app::FlightMode::Armed);
  EXPECT_EQ(f.task.stats().imu_faults, 20u);
  expect_finite_command(f.hal.last);
  f.run(1);
  EXPECT_EQ(f.task.mode(), qc::app::FlightMode::Failsafe);
  EXPECT_FALSE(f.hal.last.armed);
  for (float w : f.hal.last.rotor_rad_s) EXPECT_EQ(w, 0.0f);
  f.hal.imu = ScriptedHal::Feed::Good;  // recovery does not re-arm by itself
  f.run(10);
  EXPECT_EQ(f.task.mode(), qc::app::FlightMode::Failsafe);
}

TEST(ControlTask, SilentOrBadPoseFailsafe) {
  for (auto feed : {ScriptedHal::Feed::Silent, ScriptedHal::Feed::NaN}) {
    Fixture f;
    f.run(10);
    f.hal.pose = feed;
    f.run(21);
    EXPECT_EQ(f.task.mode(), qc::app::FlightMode::Failsafe);
    EXPECT_EQ(f.task.stats().pose_faults, feed == ScriptedHal::Feed::NaN ? 21u : 0u);
    EXPECT_GE(f.task.stats().stale_ticks, 21u);
    expect_finite_command(f.hal.last);
  }
}

TEST(ControlTask, NoSampleEverMeansNoArmedOutput) {
  Fixture f;
  f.hal.imu = ScriptedHal::Feed::Silent;
  f.run(5);
  EXPECT_EQ(f.task.mode(), qc::app::FlightMode::Failsafe);
  EXPECT_FALSE(f.hal.last.armed);
}

TEST(ControlTask, OverrunsCounted) {
  Fixture f;
  f.cfg = Fixture::make_cfg();
  qc::app::TaskConfig tight = f.cfg;
  tight.cycle_budget = 50;
  qc::app::ControlTask<float> t(f.hal, qc::flight_params<float>(), tight);
  t.arm();
  for (int k = 0; k < 7; ++k) t.tick();
  EXPECT_EQ(t.stats().overruns, 7u);
}
