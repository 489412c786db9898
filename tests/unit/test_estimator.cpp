// Euler-rate kinematics and sample plausibility checks.
#include <gtest/gtest.h>

#include <cmath>

#include "qc/core/estimator.hpp"

TEST(Estimator, BodyToEulerRatesInvertsTheForwardMap) {
  using V = qc::Vec3<double>;
  const V euler(0.3, -0.4, 1.2), rates(0.5, -1.0, 2.0);
  const double sf = std::sin(euler(0)), cf = std::cos(euler(0)), st = std::sin(euler(1)), ct = std::cos(euler(1));
  const V pqr(rates(0) - st * rates(2), cf * rates(1) + sf * ct * rates(2), -sf * rates(1) + cf * ct * rates(2));
  const V back = qc::body_to_euler_rates(euler, pqr, 0.1);
  EXPECT_NEAR((back - rates).norm(), 0.0, 1e-12);
}

TEST(Estimator, PlausibilityRejectsNonFiniteAndOutOfRange) {
  const qc::EstimatorParams<float> p;
  using V = qc::Vec3<float>;
  EXPECT_TRUE(qc::gyro_plausible(p, V(1, -2, 3)));
  EXPECT_FALSE(qc::gyro_plausible(p, V(NAN, 0, 0)));
  EXPECT_FALSE(qc::gyro_plausible(p, V(0, 100, 0)));
  EXPECT_TRUE(qc::pose_plausible(p, V(1, 2, 3), V(0, 0, 1), V(0.1f, 0.2f, 3.0f)));
  EXPECT_FALSE(qc::pose_plausible(p, V(1, 2, INFINITY), V(0, 0, 1), V(0, 0, 0)));
  EXPECT_FALSE(qc::pose_plausible(p, V(1, 2, 3), V(0, 0, 1), V(1.5f, 0, 0)));
}

TEST(Estimator, KinematicsFiniteAtGimbalLock) {
  const auto r = qc::body_to_euler_rates(qc::Vec3<float>(0, 1.5707964f, 0), qc::Vec3<float>(1, 1, 1), 0.1f);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(r(i)));
}
