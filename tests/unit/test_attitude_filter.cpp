// Complementary attitude filter: converges to the accelerometer's tilt at rest, follows the gyro
// while accelerating, ignores bad accelerometer data.
#include <gtest/gtest.h>

#include <cmath>

#include "qc/core/attitude_filter.hpp"

namespace {
using V = qc::Vec3<double>;
V specific_force_at_rest(double phi, double theta, double g = 9.81) {
  return V(-g * std::sin(theta), g * std::sin(phi) * std::cos(theta), g * std::cos(phi) * std::cos(theta));
}
const qc::AttitudeFilterParams<double> kP{};
const V kZero = V::Zero();
}  // namespace

TEST(AttitudeFilter, TiltFromAccelInvertsTheSpecificForce) {
  for (double phi : {-1.0, -0.2, 0.0, 0.4, 1.2})
    for (double theta : {-1.1, -0.3, 0.0, 0.5, 1.0}) {
      const V t = qc::tilt_from_accel(specific_force_at_rest(phi, theta));
      EXPECT_NEAR(t(0), phi, 1e-12);
      EXPECT_NEAR(t(1), theta, 1e-12);
    }
}

TEST(AttitudeFilter, ConvergesToTheTrueTiltAtRest) {
  V e = V::Zero();
  const V f = specific_force_at_rest(0.2, -0.1);
  for (int k = 0; k < 3000; ++k) e = qc::attitude_filter_step(kP, e, kZero, f, 1e-3);  // 3 s = 6 time constants
  EXPECT_NEAR(e(0), 0.2, 0.2 * std::exp(-6.0) * 1.01);
  EXPECT_NEAR(e(1), -0.1, 0.1 * std::exp(-6.0) * 1.01);
}

TEST(AttitudeFilter, GyroOnlyWhenTheAccelerometerIsNotNearOneG) {
  V e(0.1, 0.0, 3.1);
  const V rate(0.5, -0.2, 0.5);
  const V accelerating = 1.5 * specific_force_at_rest(0.0, 0.0);  // 1.5 g: not trusted
  for (int k = 0; k < 100; ++k) e = qc::attitude_filter_step(kP, e, rate, accelerating, 1e-3);
  EXPECT_NEAR(e(0), 0.1 + 0.05, 1e-12);
  EXPECT_NEAR(e(1), -0.02, 1e-12);
  EXPECT_NEAR(e(2), 3.15 - 2 * 3.141592653589793, 1e-9) << "yaw wrapped";
}

TEST(AttitudeFilter, BadAccelerometerDataIsIgnored) {
  const qc::AttitudeFilterParams<float> p;
  using F = qc::Vec3<float>;
  const F e0(0.1f, 0.2f, 0.3f);
  for (const F& bad : {F(NAN, 0, 9.81f), F(0, INFINITY, 0), F(0, 0, 0)}) {
    const F e = qc::attitude_filter_step(p, e0, F(F::Zero()), bad, 1e-3f);
    EXPECT_EQ(e, e0);
  }
}
